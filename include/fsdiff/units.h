// Physical constants and the wavelength rule, one owner for each: the
// scene loader, the CLI and the library all take them from here.
//
// A wave is given by its wavelength (m) or its frequency (Hz), never both;
// lambda = c / f. Both have bounds so that k = 2 pi / lambda and the beam
// width sigma = S lambda stay representable in the aperture's arithmetic.
#pragma once

namespace fsdiff {

/// Speed of light in vacuum, m/s (exact, SI).
constexpr double kSpeedOfLight = 299792458.0;

/// Longest wavelength accepted anywhere, m.
constexpr double kMaxWavelength_m = 1e6;
/// Lowest frequency accepted anywhere, Hz: kMaxWavelength_m as a frequency
/// (299.792458 Hz).
constexpr double kMinFrequency_hz = kSpeedOfLight / kMaxWavelength_m;
/// Highest frequency a scene file may give, Hz (a wavelength of 3 pm).
constexpr double kMaxFrequency_hz = 1e20;

/// The diffraction wavelength when neither the scene nor the caller gives
/// one, m (green light).
constexpr double kDefaultWavelength_m = 550e-9;

/// The bounds above as tests (false for NaN): the command line and the
/// library's settings check with these (the scene loader hands the same
/// bounds to its JSON number reader); each says in its own words which
/// input was out of range.
constexpr bool wavelength_in_range(double wavelength_m) {
    return wavelength_m > 0.0 && wavelength_m <= kMaxWavelength_m;
}
constexpr bool frequency_in_range(double frequency_hz) {
    return frequency_hz >= kMinFrequency_hz && frequency_hz <= kMaxFrequency_hz;
}

/// lambda = c / f: the wavelength of a frequency in Hz, in m.
constexpr double wavelength_of_frequency(double frequency_hz) {
    return kSpeedOfLight / frequency_hz;
}
/// f = c / lambda: the frequency of a wavelength in m, in Hz.
constexpr double frequency_of_wavelength(double wavelength_m) {
    return kSpeedOfLight / wavelength_m;
}

}  // namespace fsdiff
