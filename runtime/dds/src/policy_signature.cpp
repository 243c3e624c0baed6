#include "agv/dds/policy_signature.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <openssl/evp.h>
#include <openssl/pem.h>

#include <cstdio>
#include <memory>

namespace agv::dds {
namespace {

EVP_PKEY* key(void* p) { return static_cast<EVP_PKEY*>(p); }

struct FileCloser {
  void operator()(FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<FILE, FileCloser>;

}  // namespace

Sha256 sha256(std::span<const std::uint8_t> bytes) {
  Sha256 out{};
  unsigned int len = 0;
  EVP_Digest(bytes.data(), bytes.size(), out.data(), &len, EVP_sha256(), nullptr);
  return out;
}

std::string signed_bytes(const PolicyHeader& h) {
  std::string m = "agv-policy-v1";
  m.push_back('\0');
  m += h.model_id;
  m.push_back('\0');
  for (int i = 0; i < 8; ++i) m.push_back(static_cast<char>((h.version >> (8 * i)) & 0xff));  // little-endian
  m += h.state_spec_hash;
  m.push_back('\0');
  m.append(reinterpret_cast<const char*>(h.digest.data()), h.digest.size());
  m += h.key_id;
  m.push_back('\0');
  return m;
}

Ed25519Key::~Ed25519Key() { EVP_PKEY_free(key(pkey_)); }
Ed25519Key::Ed25519Key(Ed25519Key&& o) noexcept : pkey_(o.pkey_) { o.pkey_ = nullptr; }
Ed25519Key& Ed25519Key::operator=(Ed25519Key&& o) noexcept {
  std::swap(pkey_, o.pkey_);
  return *this;
}

Result<Ed25519Key> Ed25519Key::generate() {
  EVP_PKEY* p = nullptr;
  EVP_PKEY_CTX* ctx = EVP_PKEY_CTX_new_id(EVP_PKEY_ED25519, nullptr);
  const bool ok = ctx && EVP_PKEY_keygen_init(ctx) == 1 && EVP_PKEY_keygen(ctx, &p) == 1;
  EVP_PKEY_CTX_free(ctx);
  if (!ok) return Status{StatusCode::internal, "Ed25519 key generation failed"};
  return Ed25519Key(p);
}

Result<Ed25519Key> Ed25519Key::load_private_pem(const std::string& path) {
  File f(std::fopen(path.c_str(), "r"));
  if (!f) return Status{StatusCode::io_error, "cannot open key '" + path + "'"};
  EVP_PKEY* p = PEM_read_PrivateKey(f.get(), nullptr, nullptr, nullptr);
  if (!p || EVP_PKEY_id(p) != EVP_PKEY_ED25519) {
    EVP_PKEY_free(p);
    return Status{StatusCode::parse_error, "'" + path + "' is not an Ed25519 private key (PEM)"};
  }
  return Ed25519Key(p);
}

Result<Ed25519Key> Ed25519Key::load_public_pem(const std::string& path) {
  File f(std::fopen(path.c_str(), "r"));
  if (!f) return Status{StatusCode::io_error, "cannot open key '" + path + "'"};
  EVP_PKEY* p = PEM_read_PUBKEY(f.get(), nullptr, nullptr, nullptr);
  if (!p || EVP_PKEY_id(p) != EVP_PKEY_ED25519) {
    EVP_PKEY_free(p);
    return Status{StatusCode::parse_error, "'" + path + "' is not an Ed25519 public key (PEM)"};
  }
  return Ed25519Key(p);
}

namespace {

// A new file only (never over an existing key), readable by its owner only
// when `secret`, from the moment it exists.
File create_new(const std::string& path, bool secret) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, secret ? 0600 : 0644);
  return File(fd >= 0 ? ::fdopen(fd, "w") : nullptr);
}

}  // namespace

Status Ed25519Key::save(const std::string& private_path, const std::string& public_path) const {
  {
    File f = create_new(private_path, true);
    if (!f) return {StatusCode::io_error, "cannot create '" + private_path + "' (it must not exist yet)"};
    if (PEM_write_PrivateKey(f.get(), key(pkey_), nullptr, nullptr, 0, nullptr, nullptr) != 1)
      return {StatusCode::io_error, "cannot write '" + private_path + "'"};
  }
  File f = create_new(public_path, false);
  if (!f) return {StatusCode::io_error, "cannot create '" + public_path + "' (it must not exist yet)"};
  if (PEM_write_PUBKEY(f.get(), key(pkey_)) != 1) return {StatusCode::io_error, "cannot write '" + public_path + "'"};
  return Status::Ok();
}

std::string Ed25519Key::key_id() const {
  std::uint8_t raw[32];
  std::size_t len = sizeof raw;
  if (EVP_PKEY_get_raw_public_key(key(pkey_), raw, &len) != 1) return "";
  const Sha256 d = sha256({raw, len});
  static const char* hex = "0123456789abcdef";
  std::string id;
  for (int i = 0; i < 8; ++i) id += hex[d[i] >> 4], id += hex[d[i] & 15];
  return id;
}

Result<Signature> Ed25519Key::sign(std::span<const std::uint8_t> message) const {
  Signature sig{};
  std::size_t len = sig.size();
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  const bool ok = ctx && EVP_DigestSignInit(ctx, nullptr, nullptr, nullptr, key(pkey_)) == 1 &&
                  EVP_DigestSign(ctx, sig.data(), &len, message.data(), message.size()) == 1 && len == sig.size();
  EVP_MD_CTX_free(ctx);
  if (!ok) return Status{StatusCode::invalid_argument, "signing failed (is this a private key?)"};
  return sig;
}

bool Ed25519Key::verify(std::span<const std::uint8_t> message, const Signature& sig) const {
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  const bool ok = ctx && EVP_DigestVerifyInit(ctx, nullptr, nullptr, nullptr, key(pkey_)) == 1 &&
                  EVP_DigestVerify(ctx, sig.data(), sig.size(), message.data(), message.size()) == 1;
  EVP_MD_CTX_free(ctx);
  return ok;
}

Result<std::vector<std::shared_ptr<Ed25519Key>>> load_public_keys(const std::vector<std::string>& paths) {
  std::vector<std::shared_ptr<Ed25519Key>> keys;
  for (const std::string& path : paths) {
    auto k = Ed25519Key::load_public_pem(path);
    if (!k.ok()) return k.status();
    keys.push_back(std::make_shared<Ed25519Key>(std::move(k).value()));
  }
  return keys;
}

}  // namespace agv::dds
