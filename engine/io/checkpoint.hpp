// Checkpoints: a simulation's whole state, with the fingerprint of the scene it belongs to and
// an opaque record of the driving program's own state (its stage, the results so far), in one
// file with a checksum. Written atomically; a file that is truncated, corrupted, of another
// format or dimension is refused with a message naming it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "engine/sim/simulation.hpp"

namespace iksph {

template <int D>
struct Checkpoint {
  typename Simulation<D>::Snapshot state;
  std::uint64_t scene_fingerprint = 0;
  std::string program_state;
};

template <int D>
void write_checkpoint(const std::filesystem::path& path, const Checkpoint<D>& checkpoint);

// Throws InputError naming the file and what is wrong with it.
template <int D>
Checkpoint<D> read_checkpoint(const std::filesystem::path& path);

extern template void write_checkpoint(const std::filesystem::path&, const Checkpoint<2>&);
extern template void write_checkpoint(const std::filesystem::path&, const Checkpoint<3>&);
extern template Checkpoint<2> read_checkpoint(const std::filesystem::path&);
extern template Checkpoint<3> read_checkpoint(const std::filesystem::path&);

}  // namespace iksph
