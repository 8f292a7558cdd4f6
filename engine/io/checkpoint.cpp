#include "engine/io/checkpoint.hpp"

#include <fstream>
#include <sstream>

#include "engine/io/atomic_file.hpp"
#include "engine/io/bytes.hpp"

namespace iksph {

namespace {

constexpr char kMagic[8] = {'I', 'K', 'S', 'P', 'H', 'C', 'K', 'P'};
// Format 2 records the bytes of a real number: a float build's checkpoint is not a double's.
constexpr std::uint32_t kFormat = 3;  // 3: each field's component count after its name

Field field_named(const std::string& name, const std::string& what) {
  for (int k = 0; k < kFieldCount; ++k)
    if (kFieldCatalogue[k].name == name) return static_cast<Field>(k);
  throw InputError(what + ": holds a field '" + name + "' this version does not know");
}

// The field names first, then every array in the same order, so that the reader can lay out
// the store before it copies the arrays straight into place.
template <int D>
void put_particles(ByteWriter& out, const ParticleStore<D>& store) {
  out.put<std::int64_t>(store.size());
  out.put<std::int64_t>(store.next_id());
  const auto fields = store.enabled_fields();
  out.put<std::uint32_t>(fields.size());
  for (Field f : fields) {
    out.put_string(info(f).name);
    out.put<std::uint32_t>(store.components(f));
  }
  for (Field f : fields)
    for (int k = 0; k < store.components(f); ++k) {
      if (info(f).type == FieldType::real)
        out.put_array(store.real(f, k));
      else
        out.put_array(store.integer(f));
    }
}

template <int D>
ParticleStore<D> get_particles(ByteReader& in, const std::string& what) {
  ParticleStore<D> store;
  const auto n = in.get<std::int64_t>();
  const auto next_id = in.get<std::int64_t>();
  const auto field_count = in.get<std::uint32_t>();
  if (n < 0 || n > std::numeric_limits<Index>::max() || next_id < n || field_count > kFieldCount)
    throw InputError(what + ": the particle count or field list is not valid");
  for (std::uint32_t k = 0; k < field_count; ++k) {
    const Field f = field_named(in.get_string(), what);
    const auto components = in.get<std::uint32_t>();
    const bool fixed = info(f).shape != FieldShape::model;
    if ((fixed && components != static_cast<std::uint32_t>(component_count(f, D))) ||
        components < 1 || components > static_cast<std::uint32_t>(kMaxComponents))
      throw InputError(what + ": field '" + std::string(info(f).name) + "' has " +
                       std::to_string(components) + " components, which is not valid");
    if (store.has(f) && store.components(f) != static_cast<int>(components))
      throw InputError(what + ": field '" + std::string(info(f).name) + "' is listed twice");
    store.enable(f, fixed ? 0 : static_cast<int>(components));
  }
  store.resize_for_restore(static_cast<Index>(n), static_cast<Index>(next_id));
  for (Field f : store.enabled_fields())
    for (int k = 0; k < store.components(f); ++k) {
      if (info(f).type == FieldType::real)
        in.get_array(store.real(f, k));
      else
        in.get_array(store.integer(f));
    }
  return store;
}

}  // namespace

template <int D>
void write_checkpoint(const std::filesystem::path& path, const Checkpoint<D>& checkpoint) {
  ByteWriter payload;
  const auto& s = checkpoint.state;
  payload.put(checkpoint.scene_fingerprint);
  payload.put(s.time);
  payload.put(s.last_dt);
  payload.put(s.first_dt);
  payload.put<std::int64_t>(s.steps);
  payload.put<std::uint64_t>(s.pair_evaluations);
  put_particles(payload, s.particles);
  payload.put_string(checkpoint.program_state);

  ByteWriter header;
  header.put(kMagic);
  header.put(kFormat);
  header.put<std::uint32_t>(D);
  header.put<std::uint32_t>(sizeof(Real));
  header.put<std::uint64_t>(payload.bytes().size());
  header.put(fnv1a(payload.bytes()));
  AtomicFile file(path);
  file.stream() << header.bytes() << payload.bytes();
  file.commit();
}

template <int D>
Checkpoint<D> read_checkpoint(const std::filesystem::path& path) {
  const std::string what = path.string();
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(what + ": cannot open the checkpoint");
  std::stringstream text;
  text << file.rdbuf();
  const std::string bytes = text.str();

  ByteReader header(bytes, what);
  char magic[8];
  for (char& c : magic)
    c = header.get<char>();
  if (std::string_view(magic, 8) != std::string_view(kMagic, 8))
    throw InputError(what + ": not an iksph checkpoint");
  if (const auto format = header.get<std::uint32_t>(); format != kFormat)
    throw InputError(what + ": checkpoint format " + std::to_string(format) +
                     ", this version reads format " + std::to_string(kFormat));
  if (const auto dim = header.get<std::uint32_t>(); dim != D)
    throw InputError(what + ": a " + std::to_string(dim) + "D checkpoint for a " +
                     std::to_string(D) + "D scene");
  if (const auto real_bytes = header.get<std::uint32_t>(); real_bytes != sizeof(Real))
    throw InputError(what + ": written by a build computing in " +
                     (real_bytes == 4 ? std::string("float") : std::string("double")) +
                     ", this one computes in " + kPrecisionName);
  const auto size = header.get<std::uint64_t>();
  const auto checksum = header.get<std::uint64_t>();
  if (size != header.remaining())
    throw InputError(what + ": truncated (" + std::to_string(header.remaining()) + " of " +
                     std::to_string(size) + " bytes)");
  const std::string_view payload_bytes(bytes.data() + bytes.size() - size, size);
  if (fnv1a(payload_bytes) != checksum) throw InputError(what + ": corrupted (checksum mismatch)");

  ByteReader in(payload_bytes, what);
  Checkpoint<D> c;
  c.scene_fingerprint = in.get<std::uint64_t>();
  auto& s = c.state;
  s.time = in.get<Real>();
  s.last_dt = in.get<Real>();
  s.first_dt = in.get<Real>();
  s.steps = in.get<std::int64_t>();
  s.pair_evaluations = in.get<std::uint64_t>();
  s.particles = get_particles<D>(in, what);
  c.program_state = in.get_string();
  if (in.remaining() != 0) throw InputError(what + ": trailing bytes after the checkpoint");
  return c;
}

template void write_checkpoint(const std::filesystem::path&, const Checkpoint<2>&);
template void write_checkpoint(const std::filesystem::path&, const Checkpoint<3>&);
template Checkpoint<2> read_checkpoint(const std::filesystem::path&);
template Checkpoint<3> read_checkpoint(const std::filesystem::path&);

}  // namespace iksph
