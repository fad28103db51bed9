#include "svc/curve/keys.h"

#include <sys/stat.h>
#include <zmq.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace svc {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::ifstream open_or_throw(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(std::string("cannot open ") + what + " '" + path + "'");
  return in;
}

// Z85 has '#' in its alphabet, so a key may start with one: a comment is a '#' line that is
// not a key.
bool is_comment(const std::string& line) {
  return line[0] == '#' && !is_curve_key(line);
}

}  // namespace

bool is_curve_key(const std::string& z85) {
  if (z85.size() != 40) return false;
  std::uint8_t raw[32];
  return zmq_z85_decode(raw, z85.c_str()) != nullptr;
}

CurveKeyPair generate_curve_key_pair() {
  char pub[41], sec[41];
  if (zmq_curve_keypair(pub, sec) != 0) {
    throw std::runtime_error("this libzmq cannot make CurveZMQ keys (built without libsodium?)");
  }
  return {pub, sec};
}

void write_curve_key_files(const std::string& prefix, const CurveKeyPair& pair) {
  const std::string key = prefix + ".key", pub = prefix + ".pub";
  {
    // Created owner-only before the secret goes in.
    std::ofstream out(key, std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + key + "'");
    ::chmod(key.c_str(), 0600);
    out << "public " << pair.public_key << "\nsecret " << pair.secret_key << "\n";
  }
  std::ofstream out(pub, std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write '" + pub + "'");
  out << pair.public_key << "\n";
}

CurveKeyPair read_curve_key_pair(const std::string& path) {
  auto in = open_or_throw(path, "key pair file");
  CurveKeyPair pair;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;  // "public ..." lines never start with '#'
    std::istringstream words(line);
    std::string name, value;
    words >> name >> value;
    if (!is_curve_key(value) || (name != "public" && name != "secret")) {
      throw std::runtime_error("'" + path + "' line " + std::to_string(n) +
                               ": expected 'public <z85 key>' or 'secret <z85 key>'");
    }
    (name == "public" ? pair.public_key : pair.secret_key) = value;
  }
  if (pair.public_key.empty() || pair.secret_key.empty()) {
    throw std::runtime_error("'" + path + "' must hold both a public and a secret key " +
                             "(made by svc-server keygen)");
  }
  return pair;
}

std::string read_curve_public_key(const std::string& path) {
  auto in = open_or_throw(path, "public key file");
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = trim(line);
    if (line.empty() || is_comment(line)) continue;
    if (line.rfind("public ", 0) == 0) line = trim(line.substr(7));  // a .key file works too
    if (!is_curve_key(line)) {
      throw std::runtime_error("'" + path + "' line " + std::to_string(n) +
                               ": not a Z85 CurveZMQ public key (40 characters)");
    }
    return line;
  }
  throw std::runtime_error("'" + path + "' holds no key");
}

std::set<std::string> read_curve_authorized_keys(const std::string& path) {
  auto in = open_or_throw(path, "authorized keys file");
  std::set<std::string> keys;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = trim(line);
    if (line.empty() || is_comment(line)) continue;
    if (!is_curve_key(line)) {
      throw std::runtime_error("'" + path + "' line " + std::to_string(n) +
                               ": not a Z85 CurveZMQ public key (40 characters)");
    }
    keys.insert(line);
  }
  return keys;
}

}  // namespace svc
