// A camera's light paths (RenderSettings::light_paths; docs/ALGORITHM.md
// section 6b, decisions in docs/DIFFRACTION.md, "Light paths for
// cameras"): rays from the lights (render/light_tracer.h) connected to the
// camera at every vertex they scatter at, the t = 1 strategy of
// bidirectional path tracing.
//
// Why: a camera path reaches light bent into a shadow only when its
// bounce happens to hit an edge near the one point that connects it to
// the light (docs/DIFFRACTION.md, "Convergence in deep shadow"); a light
// ray diffracts wherever it meets an edge and lands where the lobe sends
// it, and the surface it lands on is connected to the camera
// deterministically.
//
// The connection. At a surface vertex x hit by a ray of power P (W) from
// direction -d, the pixel x projects to gains P f W_c
// (Camera::connect: W_c is the pixel's importance times cos theta_c / r^2),
// f the shader's "BSDF times cosine" towards the camera (w_c, the
// shader's eval with the light's side as wo: the shaders are symmetric
// but for refraction's 1 / eta^2, and delta shaders are not connected). At
// a lobe's exit point x the lobe's value towards the camera replaces f:
// g_xi cos theta_o / P(lobe) (the lobe built with the ray's own direction
// of travel). One shadow ray from x to the camera ray's start.
//
// Which paths are the light paths' (weights 0 or 1, never both):
// Diffracted: a path that went through a lobe somewhere between the light
// and the camera and whose vertex nearest the camera is a non-delta
// shader choice. The camera's paths count the rest: after a non-delta
// shader choice at their first vertex no later vertex takes a lobe (its
// shader continues with 1 - D of the throughput, PathState::surface_only),
// so every term of the vertex mixture g + (1 - D) f
// (render/diffraction_vertex.h) is counted once, as far as both sides
// build a lobe at the vertex (where only one does, because the other's
// arriving segment is shorter than the far-field length, the D share is
// counted twice or not at all: it matters only for a diffracting surface
// that reflects, within 20 lambda of a bounce); a lobe the camera sees
// directly stays theirs (a light path would put its whole lobe value into
// one pixel: fireflies). All: every path whose vertex nearest the camera
// is a lobe or a non-delta choice; camera rays then count emission they
// see directly and continue through delta choices only.
//
// Estimator: N light rays (N = pixels x spp) add P f W_c / N per
// connection; the result is radiance, W m^-2 sr^-1, per channel. A light
// ray leaves each lobe in IntegratorSettings::light_lobe_splits directions
// (splitting; render/scatter.h).
#pragma once

#include <cstdint>
#include <vector>

#include "fsdiff/render.h"
#include "render/camera.h"
#include "render/integrator.h"
#include "render/render_progress.h"
#include "render/scene_data.h"

namespace fsdiff {

/// The random stream of light ray i of a camera's light paths
/// (Rng::for_sample(seed, i, kLightPathStream)): apart from every pixel
/// sample's (seed, pixel, sample < 2^24).
constexpr std::uint64_t kLightPathStream = std::uint64_t{1} << 32;

/// Traces `rays` light rays and connects their vertices to `camera` (an
/// image of width x height) as settings.light_paths says (not Off);
/// returns radiance per pixel and channel (row-major, R G B), bit-identical
/// for any thread count (reduce_light_rays).
std::vector<double> trace_camera_light_paths(const detail::SceneData& scene,
                                             const IntegratorSettings& settings,
                                             const Camera& camera, int width, int height,
                                             std::uint64_t seed, std::uint64_t rays,
                                             RenderProgress& progress);

}  // namespace fsdiff
