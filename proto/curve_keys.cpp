#include "proto/curve_keys.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zmq.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace vivfarm::proto {

namespace {

constexpr std::size_t kZ85KeyLength = 40;
constexpr std::size_t kKeyBytes = 32;
// The first line of every secret key file `vivfarm keys new` writes.
constexpr const char* kSecretKeyMark = "# vivfarm CURVE secret key";

// The key lines of a file: (line number, first word, the rest trimmed), comments and blanks left out.
struct KeyLine {
  int number = 0;
  std::string key;
  std::string rest;
};

Expected<std::vector<KeyLine>> key_lines(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) return Error{what + " " + path + ": cannot open it (" + std::strerror(errno) + ")"};
  std::vector<KeyLine> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string key;
    if (!(words >> key) || key[0] == '#') continue;
    std::string rest;
    std::getline(words, rest);
    const auto first = rest.find_first_not_of(" \t");
    out.push_back({number, key, first == std::string::npos ? std::string() : rest.substr(first)});
  }
  return out;
}

Status write_private_file(const std::string& path, const std::string& text, bool replace) {
  const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (replace ? O_TRUNC : O_EXCL);
  const int fd = ::open(path.c_str(), flags, 0600);
  if (fd < 0) {
    return Error{"cannot write " + path + ": " + std::strerror(errno) +
                 (errno == EEXIST ? " (give --force to replace it)" : "")};
  }
  // An existing file keeps its mode through O_TRUNC: make it private too.
  const bool ok =
      ::fchmod(fd, 0600) == 0 && ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  const int saved = errno;
  ::close(fd);
  if (!ok) return Error{"cannot write " + path + ": " + std::strerror(saved)};
  return ok_status();
}

}  // namespace

bool curve_available() { return zmq_has("curve") != 0; }

std::string curve_key_bytes(const std::string& z85) {
  if (z85.size() != kZ85KeyLength) return {};
  std::array<std::uint8_t, kKeyBytes> bytes{};
  if (zmq_z85_decode(bytes.data(), z85.c_str()) == nullptr) return {};
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

std::string curve_key_text(const std::string& bytes) {
  if (bytes.size() != kKeyBytes) return {};
  std::array<char, kZ85KeyLength + 1> text{};
  if (zmq_z85_encode(text.data(), reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()) ==
      nullptr)
    return {};
  return std::string(text.data(), kZ85KeyLength);
}

Expected<CurveKeyPair> new_curve_key_pair() {
  if (!curve_available())
    return Error{"this libzmq was built without CURVE (libsodium): no keys can be made"};
  std::array<char, kZ85KeyLength + 1> pub{}, sec{};
  if (zmq_curve_keypair(pub.data(), sec.data()) != 0)
    return Error{std::string("zmq_curve_keypair failed: ") + zmq_strerror(zmq_errno())};
  return CurveKeyPair{std::string(pub.data(), kZ85KeyLength), std::string(sec.data(), kZ85KeyLength)};
}

Status write_curve_key_files(const std::string& prefix, const CurveKeyPair& keys, bool replace) {
  const std::string secret = prefix + ".key", pub = prefix + ".pub";
  if (!replace) {
    for (const std::string& path : {secret, pub}) {
      struct stat st {};
      if (::stat(path.c_str(), &st) == 0) return Error{path + " exists (give --force to replace it)"};
    }
  }
  if (Status s = write_private_file(secret,
                                    std::string(kSecretKeyMark) + ": keep it private (its public key is in " +
                                        pub + ")\n" + keys.secret_key + "\n",
                                    replace);
      !s)
    return s;
  return write_private_file(pub, "# vivfarm CURVE public key\n" + keys.public_key + "\n", replace);
}

Expected<CurveKeyPair> read_secret_key_file(const std::string& path) {
  if (!curve_available())
    return Error{"this libzmq was built without CURVE (libsodium): keys cannot be used"};
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && (st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    return Error{"secret key file " + path + " can be read by others (mode " + mode +
                 "): chmod 600 it, or make a new key with `vivfarm keys new`"};
  }
  auto lines = key_lines(path, "secret key file");
  if (!lines) return lines.error();
  if (lines->empty()) return Error{"secret key file " + path + ": no key in it"};
  const KeyLine& line = lines->front();
  if (curve_key_bytes(line.key).empty())
    return Error{"secret key file " + path + ":" + std::to_string(line.number) +
                 ": not a CURVE key (40 characters of Z85 text)"};
  std::array<char, kZ85KeyLength + 1> pub{};
  if (zmq_curve_public(pub.data(), line.key.c_str()) != 0)
    return Error{"secret key file " + path + ": cannot derive its public key"};
  return CurveKeyPair{std::string(pub.data(), kZ85KeyLength), line.key};
}

Expected<std::string> read_public_key_file(const std::string& path) {
  auto lines = key_lines(path, "public key file");
  if (!lines) return lines.error();
  if (lines->empty()) return Error{"public key file " + path + ": no key in it"};
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  if (first.find(kSecretKeyMark) != std::string::npos)
    return Error{"public key file " + path + " holds a secret key: give the .pub file"};
  const KeyLine& line = lines->front();
  if (curve_key_bytes(line.key).empty())
    return Error{"public key file " + path + ":" + std::to_string(line.number) +
                 ": not a CURVE key (40 characters of Z85 text)"};
  return line.key;
}

Expected<std::vector<AuthorizedKey>> read_authorized_keys(const std::string& path) {
  auto lines = key_lines(path, "authorized-keys file");
  if (!lines) return lines.error();
  {
    std::ifstream in(path);
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      if (line.find(kSecretKeyMark) != std::string::npos)
        return Error{"authorized-keys file " + path + ":" + std::to_string(number) +
                     ": a secret key file's text; list the .pub files' keys only"};
    }
  }
  std::vector<AuthorizedKey> out;
  for (const KeyLine& line : *lines) {
    if (curve_key_bytes(line.key).empty())
      return Error{"authorized-keys file " + path + ":" + std::to_string(line.number) +
                   ": not a CURVE public key (40 characters of Z85 text)"};
    out.push_back({line.key, line.rest});
  }
  return out;
}

bool apply_curve_client(void* socket, const CurveClientKeys& keys) {
  if (!keys.enabled()) return true;
  const auto set = [socket](int option, const std::string& z85) {
    return zmq_setsockopt(socket, option, z85.c_str(), z85.size() + 1) == 0;  // Z85: 41 bytes with its NUL
  };
  return set(ZMQ_CURVE_SERVERKEY, keys.server_public_key) && set(ZMQ_CURVE_PUBLICKEY, keys.own.public_key) &&
         set(ZMQ_CURVE_SECRETKEY, keys.own.secret_key);
}

Expected<CurveClientKeys> read_client_keys(const std::string& server_key_file, const std::string& key_file) {
  CurveClientKeys keys;
  if (server_key_file.empty() && key_file.empty()) return keys;
  if (server_key_file.empty() || key_file.empty())
    return Error{"give both --server-key (the coordinator's public key) and --key (this side's secret key)"};
  auto server = read_public_key_file(server_key_file);
  if (!server) return server.error();
  auto own = read_secret_key_file(key_file);
  if (!own) return own.error();
  keys.server_public_key = *server;
  keys.own = *own;
  return keys;
}

}  // namespace vivfarm::proto
