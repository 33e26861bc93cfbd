// SPDX-License-Identifier: MIT
#pragma once
/// demcal.ucs_batch: UCS runs of one mix at several bond strengths x K seeds, as one batch through
/// calib::Executor: the model evaluation an outer loop in Python (GrainLearning style) needs.
#include <pybind11/pybind11.h>

namespace demcal::python {

namespace py = pybind11;

[[nodiscard]] py::dict ucs_batch(const py::kwargs& kwargs);

inline constexpr const char* kUcsBatchDoc =
    "ucs_batch(mix, pb_strength_mpa=[...], **flags) -> dict\n\n"
    "Uniaxial compression of one mix at each bond strength in pb_strength_mpa (sigma_pb, MPa) x `seeds` packings, "
    "run as one batch through the executor (workers= runs at once, threads= OpenMP threads per run) with the GIL "
    "released. Every parameter set uses the same packing seeds first_seed .. first_seed + seeds - 1 (common random "
    "numbers), exactly the K runs of one `demcal calibrate` evaluation at that sigma_pb. Keyword arguments: mix, data "
    "(mix table CSV), pb_strength_mpa (list), and calibrate's run flags in snake_case: seeds, first_seed, resolution, "
    "particles, size_mm, backend, sdev_fraction, cache_dir (default .demcal_cache), workers, threads, "
    "standin_delay_s.\n"
    "Returns numpy arrays peak_stress_mpa, young_modulus_gpa, poisson_ratio, strain_at_peak (each n x seeds, NaN for "
    "a failed run), ok (n x seeds, bool), mean_peak_stress_mpa (n, over the runs that succeeded; NaN if none), and "
    "messages (list of lists), packings_generated, wall_seconds.\n"
    "ValueError: bad input; RuntimeError: no run of the batch succeeded.";

}  // namespace demcal::python
