// CURVE keys (CurveZMQ: Curve25519 key pairs, as libzmq makes and reads them) for the farm's
// encryption and admission (docs/protocol.md, "Keys"). A key is 32 bytes, written as 40
// characters of Z85 text. Key files are text: '#' lines are comments, and the first other line
// holds the key (then, in an authorized-keys file, one public key a line, a name after it).
//
//   NAME.key  the secret key (mode 0600; a secret key file others can read is refused)
//   NAME.pub  the public key, to hand to peers (the coordinator's to its workers and status
//             clients; a worker's to the coordinator's authorized-keys file)
#pragma once

#include <string>
#include <vector>

#include "base/expected.hpp"

namespace vivfarm::proto {

// Whether this libzmq was built with CURVE (libsodium); without it no key works.
bool curve_available();

struct CurveKeyPair {
  std::string public_key;  // Z85, 40 characters
  std::string secret_key;  // Z85, 40 characters
};

// A fresh key pair from libzmq (zmq_curve_keypair).
Expected<CurveKeyPair> new_curve_key_pair();

// Writes PREFIX.key (the secret) and PREFIX.pub (the public key), both mode 0600; refuses to
// replace either file unless `replace`.
Status write_curve_key_files(const std::string& prefix, const CurveKeyPair& keys, bool replace);

// A secret key file's key pair (the public key derived from the secret).
Expected<CurveKeyPair> read_secret_key_file(const std::string& path);
// A public key file's key (a .pub file; a secret key file is refused, so it is never handed on).
Expected<std::string> read_public_key_file(const std::string& path);

struct AuthorizedKey {
  std::string public_key;  // Z85
  std::string name;        // what follows it on its line ("" when nothing does)
};
// Every key of an authorized-keys file; an error names the line of a key that is not one.
Expected<std::vector<AuthorizedKey>> read_authorized_keys(const std::string& path);

// The 32 bytes of a Z85 key, or "" when `z85` is not a key.
std::string curve_key_bytes(const std::string& z85);
// The Z85 text of 32 key bytes.
std::string curve_key_text(const std::string& bytes);

// What a client (a worker, a status client) needs to reach a coordinator that serves CURVE:
// the coordinator's public key and its own key pair. Empty: the coordinator speaks in clear.
struct CurveClientKeys {
  std::string server_public_key;  // Z85
  CurveKeyPair own;
  bool enabled() const { return !server_public_key.empty(); }
};

// Sets a socket (a libzmq socket handle) up as a CURVE client of `keys`; nothing when not enabled.
// Before connect. False when libzmq refuses an option (errno says why).
bool apply_curve_client(void* socket, const CurveClientKeys& keys);

// Reads both files (either "" = none): an error when only one is given or either is unusable.
Expected<CurveClientKeys> read_client_keys(const std::string& server_key_file, const std::string& key_file);

}  // namespace vivfarm::proto
