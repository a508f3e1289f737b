// The shaders' glTF rules (registry.h), tried in this order; each rule is
// defined in its shader's file.
#include "shaders/registry.h"

#include "fsdiff/error.h"

namespace fsdiff {

extern const ShaderRule kDielectricRule, kLambertRule, kConductorRule, kMixRule;

namespace {

// Transmission first: any transmission makes the whole surface glass.
const ShaderRule* const kRules[] = {&kDielectricRule, &kLambertRule, &kConductorRule, &kMixRule};

}  // namespace

std::unique_ptr<Bsdf> make_bsdf(const MaterialParams& params) {
    for (const ShaderRule* rule : kRules)
        if (rule->accepts(params))
            return rule->make(params);
    throw Error(Error::Kind::Input, "no shader models these material parameters");
}

}  // namespace fsdiff
