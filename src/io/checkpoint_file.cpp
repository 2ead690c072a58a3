#include "io/checkpoint_file.h"

#include <cstdint>
#include <cstring>

#include "io/input_file.h"
#include "util/error.h"
#include "util/hash.h"
#include "util/output.h"

namespace millsim {
namespace {

constexpr const char* kMagic = "MILLSIM-CHECKPOINT 1\n";

void put_u64(std::string& s, std::uint64_t v) { s.append(reinterpret_cast<const char*>(&v), sizeof v); }

}  // namespace

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  std::string out = kMagic;
  const std::string head = c.header.dump();
  put_u64(out, head.size());
  out += head;
  put_u64(out, c.state.size());
  out += c.state;
  Fnv1a h;
  h.add(out.data(), out.size());
  put_u64(out, h.value());
  write_file_atomic(path, out);
}

Checkpoint read_checkpoint(const std::string& path) {
  const std::string allowed = "; allowed: a checkpoint.msc written by millsim run (outputs.checkpoint_every_s, the end of settling, Ctrl-C or SIGTERM)";
  const std::string all = read_input_file(path, kMaxBinaryFileBytes, allowed.substr(11));
  const std::size_t m = std::char_traits<char>::length(kMagic);
  if (all.compare(0, m, kMagic) != 0) throw InputError(path + ": not a millsim checkpoint (bad first line)" + allowed);
  std::size_t pos = m;
  const auto u64 = [&](const char* what) {
    std::uint64_t v = 0;
    if (all.size() - pos < sizeof v) throw InputError(path + ": truncated at the " + std::string(what) + allowed);
    std::memcpy(&v, all.data() + pos, sizeof v);
    pos += sizeof v;
    return v;
  };
  const std::uint64_t hn = u64("header length");
  if (hn > all.size() - pos) throw InputError(path + ": truncated in the header" + allowed);
  const std::string head = all.substr(pos, hn);
  pos += hn;
  const std::uint64_t sn = u64("state length");
  if (sn > all.size() - pos) throw InputError(path + ": truncated in the state records" + allowed);
  Checkpoint c;
  c.state = all.substr(pos, sn);
  pos += sn;
  const std::size_t body = pos;
  const std::uint64_t want = u64("checksum");
  if (pos != all.size()) throw InputError(path + ": " + std::to_string(all.size() - pos) + " bytes after the checksum" + allowed);
  Fnv1a h;
  h.add(all.data(), body);
  if (h.value() != want) throw InputError(path + ": checksum mismatch (the file is damaged)" + allowed);
  try {
    c.header = nlohmann::json::parse(head);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": header is not JSON (" + e.what() + ")" + allowed);
  }
  if (!c.header.is_object()) throw InputError(path + ": header is not a JSON object" + allowed);
  return c;
}

}  // namespace millsim
