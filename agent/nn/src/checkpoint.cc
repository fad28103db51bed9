#include "svc/nn/checkpoint.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <zlib.h>

#include <bit>
#include <climits>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "svc/checkpoint/v1/checkpoint.pb.h"
#include "svc/nn/atomic_file.h"
#include "svc/nn/dropout.h"

namespace svc::nn {
namespace {

namespace pb = svc::checkpoint::v1;

constexpr char kMagic[8] = {'S', 'V', 'C', 'N', 'N', 'C', 'K', 'P'};
constexpr std::size_t kVersionEnd = 8 + 4;
constexpr std::size_t kHeaderBytes = 8 + 4 + 8 + 4;

// Integers and scalars are written in the host's byte order, which the format fixes as
// little-endian (x86-64, AArch64).
static_assert(std::endian::native == std::endian::little, "checkpoints assume little-endian");

template <typename T>
void put(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

template <typename T>
T read_at(const std::string& bytes, std::size_t at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof v);
  return v;
}

std::uint32_t crc32_of(std::string_view bytes) {
  // zlib takes lengths as uInt; a checkpoint stays far below 4 GiB (protobuf's 2 GiB limit).
  return static_cast<std::uint32_t>(
      ::crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

void to_tensor(const std::string& name, const Matrix& m, pb::Tensor& t) {
  t.set_name(name);
  t.set_rows(static_cast<std::uint32_t>(m.rows()));
  t.set_cols(static_cast<std::uint32_t>(m.cols()));
  t.set_data(reinterpret_cast<const char*>(m.data()),
             sizeof(Scalar) * static_cast<std::size_t>(m.size()));
}

void to_rng(const Rng& rng, pb::RngState& out) {
  const Rng::State s = rng.state();
  for (std::uint64_t w : s.words) out.add_words(w);
  out.set_has_spare_normal(s.has_spare);
  out.set_spare_normal(s.spare);
}

std::vector<Dropout*> dropouts(Sequential& network) {
  std::vector<Dropout*> out;
  for (std::size_t i = 0; i < network.size(); ++i)
    if (auto* d = dynamic_cast<Dropout*>(&network.layer(i))) out.push_back(d);
  return out;
}

}  // namespace

CheckpointWriter::CheckpointWriter() : message_(std::make_unique<pb::Checkpoint>()) {
  message_->set_scalar_bytes(sizeof(Scalar));
}

CheckpointWriter::~CheckpointWriter() = default;

void CheckpointWriter::set(const std::string& key, const std::string& value) {
  (*message_->mutable_metadata())[key] = value;
}

void CheckpointWriter::add(const std::string& name, Sequential& network) {
  pb::Network& n = (*message_->mutable_networks())[name];
  n.Clear();
  n.set_architecture(network.describe());
  for (const auto& p : network.parameters()) {
    if (!p.value->allFinite())
      throw CheckpointError("network '" + name + "' parameter " + p.name +
                            " holds NaN or infinity: not saved");
    to_tensor(p.name, *p.value, *n.add_parameters());
  }
  for (Dropout* d : dropouts(network)) to_rng(d->rng(), *n.add_dropout_rngs());
}

void CheckpointWriter::add(const std::string& name, const Optimizer& optimizer) {
  pb::Optimizer& o = (*message_->mutable_optimizers())[name];
  o.Clear();
  o.set_kind(std::string(optimizer.kind()));
  o.set_steps(optimizer.steps());
  const std::vector<Matrix> averages = optimizer.averages();
  for (std::size_t i = 0; i < averages.size(); ++i) {
    if (!averages[i].allFinite())
      throw CheckpointError("optimiser '" + name + "' holds NaN or infinity: not saved");
    to_tensor(std::to_string(i), averages[i], *o.add_slots());
  }
}

void CheckpointWriter::add(const std::string& name, const Rng& rng) {
  pb::RngState& r = (*message_->mutable_rngs())[name];
  r.Clear();
  to_rng(rng, r);
}

void CheckpointWriter::set_counter(const std::string& name, std::uint64_t value) {
  (*message_->mutable_counters())[name] = value;
}

void CheckpointWriter::set_number(const std::string& name, double value) {
  if (!std::isfinite(value))
    throw CheckpointError("number '" + name + "' is NaN or infinite: not saved");
  (*message_->mutable_numbers())[name] = value;
}

void CheckpointWriter::save(const std::string& path) const {
  const std::size_t size = message_->ByteSizeLong();
  if (size > static_cast<std::size_t>(INT_MAX))
    throw CheckpointError(path + ": checkpoint of " + std::to_string(size) +
                          " bytes is over protobuf's 2 GiB limit (a smaller replay memory?)");
  std::string payload;
  {
    // Deterministic, so the same state always gives the same bytes (maps in key order).
    google::protobuf::io::StringOutputStream stream(&payload);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    if (!message_->SerializeToCodedStream(&coded))
      throw CheckpointError(path + ": cannot serialise the checkpoint");
  }
  std::string header(kMagic, sizeof kMagic);
  put(header, kCheckpointVersion);
  put(header, static_cast<std::uint64_t>(payload.size()));
  put(header, crc32_of(payload));
  try {
    write_file_atomically(path, {header, payload});
  } catch (const std::runtime_error& e) {
    throw CheckpointError(e.what());
  }
}

CheckpointReader::CheckpointReader(const std::string& path)
    : path_(path), message_(std::make_unique<pb::Checkpoint>()) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw CheckpointError(path + ": checkpoint file not found or not readable");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string bytes = ss.str();
  auto truncated = [&] {
    return CheckpointError(path + ": truncated checkpoint (" + std::to_string(bytes.size()) +
                           " bytes, the header alone is " + std::to_string(kHeaderBytes) + ")");
  };
  if (bytes.size() < kVersionEnd) throw truncated();
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw CheckpointError(path + ": not an svc checkpoint (bad magic)");
  const auto version = read_at<std::uint32_t>(bytes, 8);
  if (version != kCheckpointVersion)
    throw CheckpointError(
        path + ": checkpoint format version " + std::to_string(version) +
        ", this program reads version " + std::to_string(kCheckpointVersion) +
        (version == 1 ? " (version 1 has no optimiser state: train it again)" : ""));
  if (bytes.size() < kHeaderBytes) throw truncated();
  const auto length = read_at<std::uint64_t>(bytes, 12);
  const auto crc = read_at<std::uint32_t>(bytes, 20);
  const std::size_t have = bytes.size() - kHeaderBytes;
  if (length > have)
    throw CheckpointError(path + ": truncated checkpoint (header announces " +
                          std::to_string(length) + " message bytes, file has " +
                          std::to_string(have) + ")");
  if (length < have)
    throw CheckpointError(path + ": trailing bytes after the checkpoint message (corrupt file)");
  const std::string_view payload = std::string_view(bytes).substr(kHeaderBytes);
  if (crc32_of(payload) != crc) throw CheckpointError(path + ": checksum mismatch (corrupt file)");
  if (payload.size() > static_cast<std::size_t>(INT_MAX) ||
      !message_->ParseFromArray(payload.data(), static_cast<int>(payload.size())))
    throw CheckpointError(path + ": the checkpoint message does not parse (corrupt file)");
  if (message_->scalar_bytes() != sizeof(Scalar))
    throw CheckpointError(path + ": checkpoint holds " + std::to_string(message_->scalar_bytes()) +
                          "-byte numbers, this build uses " + std::to_string(sizeof(Scalar)));
}

CheckpointReader::~CheckpointReader() = default;

bool CheckpointReader::has(const std::string& key) const {
  return message_->metadata().count(key) != 0;
}

const std::string& CheckpointReader::get(const std::string& key) const {
  auto it = message_->metadata().find(key);
  if (it == message_->metadata().end())
    throw CheckpointError(path_ + ": checkpoint has no '" + key + "'");
  return it->second;
}

void CheckpointReader::load(const std::string& name, Sequential& network) const {
  Restore(*this).network(name, network).apply();
}

// ---------------------------------------------------------------------------------------

namespace {

// A saved tensor as a matrix of the expected shape, or an explanation of why not.
Matrix from_tensor(const pb::Tensor& t, Eigen::Index rows, Eigen::Index cols,
                   const std::string& where) {
  if (t.rows() != rows || t.cols() != cols)
    throw std::invalid_argument(where + " shape mismatch: file has " + std::to_string(t.rows()) +
                                "x" + std::to_string(t.cols()) + ", expected " +
                                std::to_string(rows) + "x" + std::to_string(cols));
  if (t.data().size() != sizeof(Scalar) * static_cast<std::size_t>(rows * cols))
    throw std::invalid_argument(where + " holds " + std::to_string(t.data().size()) +
                                " bytes for a " + std::to_string(rows) + "x" +
                                std::to_string(cols) + " matrix (corrupt file)");
  Matrix m(rows, cols);
  std::memcpy(m.data(), t.data().data(), t.data().size());
  if (!m.allFinite()) throw std::invalid_argument(where + " holds NaN or infinity");
  return m;
}

Rng::State from_rng(const pb::RngState& r, const std::string& where) {
  Rng::State s;
  if (r.words_size() != 4)
    throw std::invalid_argument(where + " has " + std::to_string(r.words_size()) +
                                " state words, not 4");
  bool any = false;
  for (int i = 0; i < 4; ++i) any |= (s.words[i] = r.words(i)) != 0;
  // xoshiro's all-zero state is a fixed point: never a state a generator can reach.
  if (!any) throw std::invalid_argument(where + " is all zero (corrupt file)");
  s.has_spare = r.has_spare_normal();
  s.spare = r.spare_normal();
  return s;
}

}  // namespace

CheckpointError Restore::error(const std::string& what) const {
  return CheckpointError(reader_.path() + ": " + what);
}

Restore& Restore::network(const std::string& name, Sequential& network) {
  const auto& all = reader_.message().networks();
  auto it = all.find(name);
  if (it == all.end()) throw error("checkpoint has no network '" + name + "'");
  const pb::Network& saved = it->second;
  const std::string want = network.describe();
  if (saved.architecture() != want)
    throw error("network '" + name + "' architecture mismatch: file has [" + saved.architecture() +
                "], expected [" + want + "]");
  auto params = network.parameters();
  if (static_cast<std::size_t>(saved.parameters_size()) != params.size())
    throw error("network '" + name + "' parameter count mismatch");
  std::vector<Matrix> values;
  try {
    for (std::size_t i = 0; i < params.size(); ++i) {
      const pb::Tensor& t = saved.parameters(static_cast<int>(i));
      const std::string where = "network '" + name + "' parameter " + params[i].name;
      if (t.name() != params[i].name) throw std::invalid_argument(where + " named " + t.name());
      values.push_back(from_tensor(t, params[i].value->rows(), params[i].value->cols(), where));
    }
  } catch (const std::invalid_argument& e) {
    throw error(e.what());
  }
  const auto layers = dropouts(network);
  if (static_cast<std::size_t>(saved.dropout_rngs_size()) != layers.size())
    throw error("network '" + name + "' has " + std::to_string(saved.dropout_rngs_size()) +
                " dropout generators, expected " + std::to_string(layers.size()));
  std::vector<Rng::State> masks;
  try {
    for (int i = 0; i < saved.dropout_rngs_size(); ++i)
      masks.push_back(from_rng(saved.dropout_rngs(i), "network '" + name + "' dropout generator"));
  } catch (const std::invalid_argument& e) {
    throw error(e.what());
  }
  commits_.push_back([params, values = std::move(values), layers, masks = std::move(masks)] {
    for (std::size_t i = 0; i < params.size(); ++i) *params[i].value = values[i];
    for (std::size_t i = 0; i < layers.size(); ++i) layers[i]->rng().set_state(masks[i]);
  });
  return *this;
}

Restore& Restore::optimizer(const std::string& name, Optimizer& optimizer,
                            const std::vector<Parameter>& params) {
  const auto& all = reader_.message().optimizers();
  auto it = all.find(name);
  if (it == all.end()) throw error("checkpoint has no optimiser '" + name + "'");
  const pb::Optimizer& saved = it->second;
  if (saved.kind() != optimizer.kind())
    throw error("optimiser '" + name + "' is " + saved.kind() + " in the file, " +
                std::string(optimizer.kind()) + " here");
  const auto per = static_cast<std::size_t>(optimizer.averages_per_parameter());
  const auto slots = static_cast<std::size_t>(saved.slots_size());
  if (slots != 0 && slots != per * params.size())
    throw error("optimiser '" + name + "' has " + std::to_string(slots) + " averages, expected " +
                std::to_string(per * params.size()) + " (" + std::to_string(per) + " for each of " +
                std::to_string(params.size()) + " parameters)");
  if (slots == 0 && saved.steps() != 0)
    throw error("optimiser '" + name + "' took steps but has no averages (corrupt file)");
  std::vector<Matrix> averages;
  try {
    for (std::size_t k = 0; k < slots; ++k) {
      const Parameter& p = params[k % params.size()];
      averages.push_back(from_tensor(saved.slots(static_cast<int>(k)), p.value->rows(),
                                     p.value->cols(),
                                     "optimiser '" + name + "' average of " + p.name));
    }
  } catch (const std::invalid_argument& e) {
    throw error(e.what());
  }
  commits_.push_back([&optimizer, steps = saved.steps(), averages = std::move(averages)]() mutable {
    optimizer.restore(steps, std::move(averages));
  });
  return *this;
}

Restore& Restore::rng(const std::string& name, Rng& rng) {
  const auto& all = reader_.message().rngs();
  auto it = all.find(name);
  if (it == all.end()) throw error("checkpoint has no random generator '" + name + "'");
  Rng::State state;
  try {
    state = from_rng(it->second, "random generator '" + name + "'");
  } catch (const std::invalid_argument& e) {
    throw error(e.what());
  }
  commits_.push_back([&rng, state] { rng.set_state(state); });
  return *this;
}

Restore& Restore::counter(const std::string& name, std::uint64_t& value) {
  const auto& all = reader_.message().counters();
  auto it = all.find(name);
  if (it == all.end()) throw error("checkpoint has no counter '" + name + "'");
  commits_.push_back([&value, v = it->second] { value = v; });
  return *this;
}

Restore& Restore::number(const std::string& name, double& value) {
  const auto& all = reader_.message().numbers();
  auto it = all.find(name);
  if (it == all.end()) throw error("checkpoint has no number '" + name + "'");
  if (!std::isfinite(it->second)) throw error("number '" + name + "' is NaN or infinite");
  commits_.push_back([&value, v = it->second] { value = v; });
  return *this;
}

Restore& Restore::then(std::function<void()> commit) {
  commits_.push_back(std::move(commit));
  return *this;
}

void Restore::apply() {
  for (auto& commit : commits_) commit();
  commits_.clear();
}

}  // namespace svc::nn
