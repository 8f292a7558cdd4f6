// `iksph run` and `iksph check`: build the scene's simulation, drive its stage schedule and
// write the results. The schedule lives here, not in the engine.
#pragma once

#include <cstdint>
#include <filesystem>

#include "apps/iksph/options.hpp"
#include "apps/iksph/safety_trial.hpp"
#include "engine/scene/scene.hpp"

namespace iksph::app {

// Returns the process exit code: 0 done, 3 numerical fault (InputError propagates: 2).
int run(const Scene& scene, const RunOptions& options);
int check(const Scene& scene);
// A safety trial (options.trial_*): `scene` has the reduced strength; the stage's end state
// must come from a run of the scene with fingerprint `base_fingerprint`.
int run_trial(const Scene& scene, const RunOptions& options, std::uint64_t base_fingerprint);

// The index of the stage of that name; throws InputError listing the stages.
std::size_t stage_index(const Scene& scene, const std::string& name);
// Where --settled-end writes the end state of stage `stage` (0-based) in a results folder.
std::filesystem::path stage_checkpoint_path(const std::filesystem::path& dir, std::size_t stage);
// Beside it, how that state settled (its first line) and the trials' displacement limit (its
// second, limit_line).
std::filesystem::path stage_note_path(const std::filesystem::path& dir, std::size_t stage);
// That note, read; throws InputError where there is none.
StageNote read_stage_note(const std::filesystem::path& dir, std::size_t stage);

}  // namespace iksph::app
