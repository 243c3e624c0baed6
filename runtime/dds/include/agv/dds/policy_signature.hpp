#pragma once
// Signing and verifying policy updates: SHA-256 of the ONNX bytes and an
// Ed25519 signature (OpenSSL 3) over a canonical header that includes that
// digest, so the signature covers the header and, through the digest, every
// byte of the model.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "agv/status.hpp"

namespace agv::dds {

using Sha256 = std::array<std::uint8_t, 32>;
using Signature = std::array<std::uint8_t, 64>;

Sha256 sha256(std::span<const std::uint8_t> bytes);

// The fields a signature covers.
struct PolicyHeader {
  std::string model_id;
  std::uint64_t version = 0;
  std::string state_spec_hash;
  Sha256 digest{};
  std::string key_id;
};
std::string signed_bytes(const PolicyHeader& h);

// An Ed25519 key (private for signing, or public only for verifying).
class Ed25519Key {
 public:
  static Result<Ed25519Key> generate();
  static Result<Ed25519Key> load_private_pem(const std::string& path);
  static Result<Ed25519Key> load_public_pem(const std::string& path);
  ~Ed25519Key();
  Ed25519Key(Ed25519Key&&) noexcept;
  Ed25519Key& operator=(Ed25519Key&&) noexcept;

  Status save(const std::string& private_path, const std::string& public_path) const;
  // First 16 hex digits of SHA-256 of the raw public key.
  std::string key_id() const;
  Result<Signature> sign(std::span<const std::uint8_t> message) const;
  bool verify(std::span<const std::uint8_t> message, const Signature& sig) const;

 private:
  explicit Ed25519Key(void* pkey) : pkey_(pkey) {}
  void* pkey_ = nullptr;  // EVP_PKEY*, owned
};

// Public keys (agv keygen's KEY.pub), each a trusted signer.
Result<std::vector<std::shared_ptr<Ed25519Key>>> load_public_keys(const std::vector<std::string>& paths);

inline std::span<const std::uint8_t> as_bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

}  // namespace agv::dds
