#include "svc/nn/checkpoint.h"

#include <bit>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "svc/nn/checksum.h"

namespace svc::nn {
namespace {

constexpr char kMagic[8] = {'S', 'V', 'C', 'N', 'N', 'C', 'K', 'P'};
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 8 + 4;
// No real network comes near this; a corrupt length must not become a huge allocation.
constexpr std::uint64_t kMaxPayload = 1ull << 32;

// Integers and scalars are written in the host's byte order, which the header's layout
// assumes to be little-endian (x86-64, AArch64).
static_assert(std::endian::native == std::endian::little, "checkpoints assume little-endian");

class Out {
 public:
  template <typename T>
  void put(T v) {
    buf_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void str(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    buf_ += s;
  }
  void raw(const void* p, std::size_t n) { buf_.append(static_cast<const char*>(p), n); }
  const std::string& bytes() const { return buf_; }

 private:
  std::string buf_;
};

class In {
 public:
  In(std::string_view bytes, const std::string& path) : bytes_(bytes), path_(path) {}
  template <typename T>
  T get() {
    T v;
    std::memcpy(&v, need(sizeof v), sizeof v);
    return v;
  }
  std::string str() {
    const auto n = get<std::uint32_t>();
    return std::string(need(n), n);
  }
  const char* need(std::size_t n) {
    if (n > bytes_.size() - pos_)
      throw CheckpointError(path_ + ": checkpoint payload ends early (corrupt file)");
    const char* p = bytes_.data() + pos_;
    pos_ += n;
    return p;
  }
  bool done() const { return pos_ == bytes_.size(); }

 private:
  std::string_view bytes_;
  const std::string& path_;
  std::size_t pos_ = 0;
};

}  // namespace

void CheckpointWriter::add(const std::string& name, Sequential& network) {
  Saved s{name, network.describe(), {}};
  for (const auto& p : network.parameters()) s.params.emplace_back(p.name, *p.value);
  networks_.push_back(std::move(s));
}

void CheckpointWriter::save(const std::string& path) const {
  Out payload;
  payload.put(static_cast<std::uint32_t>(metadata_.size()));
  for (const auto& [k, v] : metadata_) {
    payload.str(k);
    payload.str(v);
  }
  payload.put(static_cast<std::uint32_t>(networks_.size()));
  for (const auto& n : networks_) {
    payload.str(n.name);
    payload.str(n.architecture);
    payload.put(static_cast<std::uint32_t>(n.params.size()));
    for (const auto& [pname, m] : n.params) {
      payload.str(pname);
      payload.put(static_cast<std::uint32_t>(m.rows()));
      payload.put(static_cast<std::uint32_t>(m.cols()));
      payload.raw(m.data(), sizeof(Scalar) * static_cast<std::size_t>(m.size()));
    }
  }
  Out file;
  file.raw(kMagic, sizeof kMagic);
  file.put(kCheckpointVersion);
  file.put(static_cast<std::uint32_t>(sizeof(Scalar)));
  file.put(static_cast<std::uint64_t>(payload.bytes().size()));
  file.put(crc32(payload.bytes()));
  file.raw(payload.bytes().data(), payload.bytes().size());

  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw CheckpointError(path + ": cannot open for writing");
    f.write(file.bytes().data(), static_cast<std::streamsize>(file.bytes().size()));
    f.flush();
    if (!f) throw CheckpointError(path + ": write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw CheckpointError(path + ": cannot replace: " + ec.message());
}

CheckpointReader::CheckpointReader(const std::string& path) : path_(path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw CheckpointError(path + ": checkpoint file not found or not readable");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string bytes = ss.str();
  if (bytes.size() < kHeaderBytes)
    throw CheckpointError(path + ": truncated checkpoint (" + std::to_string(bytes.size()) +
                          " bytes, the header alone is " + std::to_string(kHeaderBytes) + ")");
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw CheckpointError(path + ": not an svc checkpoint (bad magic)");
  In header(std::string_view(bytes).substr(8, kHeaderBytes - 8), path_);
  const auto version = header.get<std::uint32_t>();
  const auto scalar = header.get<std::uint32_t>();
  const auto length = header.get<std::uint64_t>();
  const auto crc = header.get<std::uint32_t>();
  if (version != kCheckpointVersion)
    throw CheckpointError(path + ": checkpoint format version " + std::to_string(version) +
                          ", this program reads version " + std::to_string(kCheckpointVersion));
  if (scalar != sizeof(Scalar))
    throw CheckpointError(path + ": checkpoint holds " + std::to_string(scalar) +
                          "-byte numbers, this build uses " + std::to_string(sizeof(Scalar)));
  if (length > kMaxPayload || bytes.size() - kHeaderBytes < length)
    throw CheckpointError(path + ": truncated checkpoint (header announces " +
                          std::to_string(length) + " payload bytes, file has " +
                          std::to_string(bytes.size() - kHeaderBytes) + ")");
  if (bytes.size() - kHeaderBytes > length)
    throw CheckpointError(path + ": trailing bytes after the checkpoint payload (corrupt file)");
  const std::string_view payload = std::string_view(bytes).substr(kHeaderBytes);
  if (crc32(payload) != crc) throw CheckpointError(path + ": checksum mismatch (corrupt file)");

  In in(payload, path_);
  const auto nmeta = in.get<std::uint32_t>();
  for (std::uint32_t i = 0; i < nmeta; ++i) {
    std::string k = in.str();
    metadata_[k] = in.str();
  }
  const auto nnet = in.get<std::uint32_t>();
  for (std::uint32_t i = 0; i < nnet; ++i) {
    std::string name = in.str();
    Saved s;
    s.architecture = in.str();
    const auto nparam = in.get<std::uint32_t>();
    for (std::uint32_t k = 0; k < nparam; ++k) {
      std::string pname = in.str();
      const auto rows = in.get<std::uint32_t>();
      const auto cols = in.get<std::uint32_t>();
      const std::uint64_t count = std::uint64_t{rows} * cols;
      const char* data = in.need(count * sizeof(Scalar));
      Matrix m(rows, cols);
      std::memcpy(m.data(), data, count * sizeof(Scalar));
      if (!m.allFinite())
        throw CheckpointError(path + ": network '" + name + "' parameter " + pname +
                              " holds NaN or infinity");
      s.params.emplace_back(std::move(pname), std::move(m));
    }
    networks_[name] = std::move(s);
  }
  if (!in.done()) throw CheckpointError(path + ": unexpected bytes in the payload (corrupt file)");
}

const std::string& CheckpointReader::get(const std::string& key) const {
  auto it = metadata_.find(key);
  if (it == metadata_.end()) throw CheckpointError(path_ + ": checkpoint has no '" + key + "'");
  return it->second;
}

void CheckpointReader::load(const std::string& name, Sequential& network) const {
  auto it = networks_.find(name);
  if (it == networks_.end())
    throw CheckpointError(path_ + ": checkpoint has no network '" + name + "'");
  const Saved& s = it->second;
  const std::string want = network.describe();
  if (s.architecture != want)
    throw CheckpointError(path_ + ": network '" + name + "' architecture mismatch: file has [" +
                          s.architecture + "], expected [" + want + "]");
  auto params = network.parameters();
  if (params.size() != s.params.size())
    throw CheckpointError(path_ + ": network '" + name + "' parameter count mismatch");
  for (std::size_t i = 0; i < params.size(); ++i) {
    const Matrix& m = s.params[i].second;
    if (s.params[i].first != params[i].name || m.rows() != params[i].value->rows() ||
        m.cols() != params[i].value->cols())
      throw CheckpointError(path_ + ": network '" + name + "' parameter " + params[i].name +
                            " shape mismatch");
  }
  for (std::size_t i = 0; i < params.size(); ++i) *params[i].value = s.params[i].second;
}

}  // namespace svc::nn
