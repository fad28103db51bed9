// CurveZMQ key files, shared by svc-server and every client.
//
// A key pair file (what `svc-server keygen` writes as NAME.key, mode 0600) holds two lines,
// `public <z85>` and `secret <z85>`; a public key file (NAME.pub) holds the Z85 public key
// on one line. An authorized-keys file lists one Z85 public key a line; `#` starts a comment.
// Z85 keys are 40 characters. Every malformed file is a std::runtime_error naming the file
// and the line.
#pragma once

#include <set>
#include <string>

namespace svc {

struct CurveKeyPair {
  std::string public_key;  // Z85
  std::string secret_key;  // Z85
};

CurveKeyPair generate_curve_key_pair();
// Writes PREFIX.key (the pair, readable by the owner only) and PREFIX.pub.
void write_curve_key_files(const std::string& prefix, const CurveKeyPair& pair);
CurveKeyPair read_curve_key_pair(const std::string& path);
std::string read_curve_public_key(const std::string& path);
std::set<std::string> read_curve_authorized_keys(const std::string& path);
// True for 40 characters of Z85 that decode to a 32-byte key.
bool is_curve_key(const std::string& z85);

}  // namespace svc
