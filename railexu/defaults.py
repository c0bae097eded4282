"""Every default value of railexu, in one place (like python-control's ``config.defaults``).

Keys are the scenario key paths ``section.key``; values are SI unless the key says otherwise.
The dataclasses in :mod:`railexu.scenario` read their defaults from here each time an object is
made (not at import), so a study or a bogie model that changes a default changes it everywhere.
"""
from __future__ import annotations

from importlib import resources
from pathlib import Path

#: Standard gravity, m/s^2 (also the default of ``solver.gravity``).
STANDARD_GRAVITY = 9.81

defaults: dict[str, object] = {
    # [vehicle]
    "vehicle.wheel_radius": 0.46,  # m
    # continuous track and its 2-DOF fit
    "track.loss_transition_frequency": 5.0,  # Hz, hysteretic loss eta*tanh(f/f_t), real at 0 Hz; 0: eta*sign(f)
    "track.fit_min_frequency": 20.0,  # Hz, band of the 2-DOF fit and its error report
    "track.fit_max_frequency": 2000.0,  # Hz
    "track.fit_points": 400,  # log-spaced frequencies in the fit band
    # [contact]
    "contact.model": "both",
    "contact.young_modulus": 210e9,  # Pa, steel
    "contact.poisson_ratio": 0.3,  # 1
    "contact.wheel_transverse_radius": float("inf"),  # m, a cylindrical (conical) tread
    # [track]
    "track.model": "two_dof",
    "track.support": "ballast",
    "track.beam": "euler",
    "track.discrete_support": "ballast",  # the discrete track's support under the sleepers
    # Euler beam elements per sleeper span of the discrete track (even): 4 (0.15 m at d = 0.6 m) puts the
    # built model's receptance within 0.02 dB of the periodic solution to 3 kHz (6: 0.004 dB, 2: 0.31 dB)
    # with a third fewer coordinates than 6
    "track.elements_per_span": 4,
    # the same for a Timoshenko rail (beam = "timoshenko"): its element converges like h^2 in frequency;
    # 12 puts the built model within 0.2 dB of the periodic solution to 3 kHz (6: 0.76 dB)
    "track.timoshenko_elements_per_span": 12,
    "track.loss_reference_frequency": 500.0,  # Hz, discrete track: a loss factor eta becomes c = eta k / (2 pi f_r)
    "track.contact_coupling": "auto",  # discrete track: "auto", "implicit" or "predicted" contacts
    # largest step at which "auto" predicts the contact forces (the flat impact of the global model:
    # 5e-5 of the peak off the implicit solution at 1e-5 s, 0.8 % at 5e-5 s, 15 % at 1e-4 s)
    "track.predicted_max_step": 2e-5,  # s
    "track.end_clearance": 10.0,  # m, least distance of a wheel or the receiver from a discrete rail's end
    "track.shear_coefficient": 0.4,  # 1, Timoshenko shear coefficient of a rail section
    # [profile]
    "profile.contact_filter": "none",
    "profile.flat.shape": "rounded",
    "profile.flat.follow": "wheel_centre",
    "profile.flat.start": 0.0,  # m
    "profile.random.surface": "wheel",
    "profile.random.lines_per_band": 16,
    "profile.random.min_wavelength": 0.003,  # m
    "profile.random.max_wavelength": 0.5,  # m
    "profile.harmonic.phase": 0.0,  # rad
    "profile.measured.position_unit": "m",
    "profile.measured.height_unit": "m",
    # plausibility limits of irregularities (beyond them a value is a unit error, refused):
    "profile.max_height": 5e-3,  # m, largest radius reduction / amplitude of an irregularity
    "profile.max_flat_depth_ratio": 0.02,  # 1, deepest flat as a fraction of the wheel radius
    "profile.circumference_tolerance": 0.02,  # 1, a wheel table spans one circumference within this
    # [solver]
    "solver.gravity": STANDARD_GRAVITY,
    "solver.scheme": "generalized_alpha",
    "solver.spectral_radius": 1.0,  # 1, generalized-alpha rho_inf (1: trapezoidal, no numerical damping)
    # Newton tolerance of the implicit scheme, relative to the residual scale: 1e-5 changes the peak
    # force by 3e-8 (relative) against 1e-8, far below the 1e-5 s step's own error (~1e-4), and
    # saves ~15 % of the run time (railexu bench); 1e-4 starts to move the peak (4e-6)
    "solver.newton_relative_tolerance": 1e-5,
    "solver.discrete_absolute_tolerance": 1e-6,  # N, Newton's absolute tolerance on a discrete track (round-off floor ~1e-7 N)
    # [bogie]
    "bogie.wheelsets": 1,
    "bogie.wheelbase": 2.5,  # m
    "bogie.start": 0.0,  # m
    # post-processing
    "post.velocity_reference": 1e-9,  # m/s, ISO 1683 reference for velocity levels
    "post.kernel_max_frequency": 5000.0,  # Hz
    "post.kernel_frequency_step": 0.5,  # Hz
    "post.kernel_length": 20.0,  # m, half-length of the tabulated distance grid
    "post.kernel_taper": 0.2,  # 1, cos^2 roll-off over the top fraction of the band
    "post.kernel_crossover_frequency": 150.0,  # Hz, exp(-(f/f_c)^4) split: long low band / fine band
    "post.kernel_energy_tolerance": 1e-6,  # 1, energy of the fine band left after its time window
    # 1, energy of the fine band left before its time window (the precursor): 1e-6 cut the ringing
    # a zero-phase crossover makes of a lightly damped resonance (pad and ballast eta = 0.1: 5 %
    # error on a passing load at 36 km/h); 1e-8 gives 0.1 % for +13 % fine-band lags on Thompson's track
    "post.kernel_precursor_energy_tolerance": 1e-8,
    "post.kernel_time_taper": 0.5,  # 1, cos^2 time taper length / window length beyond the tolerance
    "post.kernel_distance_taper": 0.2,  # 1, cos^2 fade of the table over the outer fraction of its length
    "post.kernel_points_per_wavelength": 20,  # distance grid: points per shortest bending wavelength
    "post.kernel_interpolation": "cubic",  # "cubic" or "linear" interpolation of the kernel in distance
    "post.receiver_output_step": 5e-5,  # s, receiver velocity sampled at 20 kHz
    # analysis windows and measures (railexu.post.windows, levels, spectra, decimate, rounding)
    "post.displacement_reference": 1e-12,  # m, ISO 1683 reference for displacement levels
    "post.acceleration_reference": 1e-6,  # m/s^2, ISO 1683 reference for acceleration levels
    "post.force_reference": 1.0,  # N, force levels dB re 1 N (railway practice; ISO 1683 has 1e-6 N)
    "analysis.settling_time": "auto",  # s or "auto": the rule of railexu.post.run_analysis
    "analysis.max_settling_fraction": 0.75,  # 1, an "auto" settling time is capped here: a quarter of the run is left
    "analysis.spectrum_max_frequency": 5000.0,  # Hz, highest band centre / PSD line of the run's spectra
    "analysis.settling_tolerance": 0.01,  # 1, amplitude left of the slowest mode's free decay
    "analysis.settling_periods": 3,  # at least this many excitation (wheel-passing) periods
    "analysis.passage_distance": 10.0,  # m, passage window: leading axle this far before, last past
    "analysis.running_rms_time": 1.0,  # s, ISO 2631-1 running RMS, linear integration time tau
    "analysis.fast_time_constant": 0.125,  # s, exponential 'fast' time weighting (IEC 61672-1 F)
    "analysis.psd_segment_duration": 0.1,  # s, Welch segment (10 Hz lines), Hann, 50 % overlap
    "output.sample_rate": 20000.0,  # Hz, stored time histories: at least this (decimated from the solver rate)
    "output.format": "csv",  # "csv" (a file per wheel) or "hdf5" (one histories.h5 per run)
    "output.stopband_attenuation": 80.0,  # dB, anti-alias FIR of the decimation, from f_out/2
    "output.significant_digits": 6,  # numbers in summary.json
}


def default_scenario_path() -> Path:
    """The built-in default scenario, the global model of the paper: what ``railexu run`` runs
    without a scenario (a bogie with a wheel flat on the fitted ballasted track, a receiver)."""
    return Path(str(resources.files("railexu") / "data" / "default.toml"))


def harmonic_scenario_path() -> Path:
    """The built-in single-wheel scenario: a harmonic profile on a 2-DOF ballasted track, nonlinear
    and linearised Hertz. Tests, ``railexu bench`` and the studies start from it."""
    return Path(str(resources.files("railexu") / "data" / "harmonic.toml"))

#: Size limits, read when a run or a study is checked (so a change here, or ``--max-memory`` and
#: ``--max-cases`` on the command line, applies to the next one).
limits: dict[str, object] = {
    # bytes a run may allocate for its histories and profiles; None: half the machine's physical memory
    "max_memory_bytes": None,
    # cases a study may have (counted before any is built)
    "max_cases": 100_000,
    # wheelsets of a bogie: every wheel adds 3 DOF to one dense system (EigenDense), whose cost grows
    # with the cube of its size; 200 wheelsets are 600 DOF
    "max_wheelsets": 200,
}
