#include "oril_learning/core/runtime/artifact_manifest.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "oril_episodes/atomic_file.h"
#include "oril_learning/core/runtime/text_file.h"

namespace oril_learning {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kManifestFormatVersion = 1;

// SHA-256 (FIPS 180-4), streaming.
class Sha256 {
 public:
  void Update(const unsigned char* data, size_t size) {
    for (size_t i = 0; i < size; ++i) {
      block_[fill_++] = data[i];
      if (fill_ == block_.size()) {
        Compress();
        fill_ = 0;
      }
    }
    bytes_ += size;
  }

  std::string HexDigest() {
    const uint64_t bits = bytes_ * 8;
    const unsigned char one = 0x80, zero = 0x00;
    Update(&one, 1);
    while (fill_ != 56) Update(&zero, 1);
    unsigned char length[8];
    for (int i = 0; i < 8; ++i) length[i] = (bits >> (56 - 8 * i)) & 0xff;
    Update(length, 8);
    static const char kHex[] = "0123456789abcdef";
    std::string out;
    for (const uint32_t word : state_) {
      for (int shift = 28; shift >= 0; shift -= 4) {
        out += kHex[(word >> shift) & 0xf];
      }
    }
    return out;
  }

 private:
  static uint32_t Rotr(uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }

  void Compress() {
    static constexpr std::array<uint32_t, 64> kRound = {
        0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1,
        0x923f82a4, 0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3,
        0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786,
        0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
        0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147,
        0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13,
        0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
        0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
        0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a,
        0x5b9cca4f, 0x682e6ff3, 0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208,
        0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};
    uint32_t w[64];
    for (int i = 0; i < 16; ++i) {
      w[i] = static_cast<uint32_t>(block_[4 * i]) << 24 |
             static_cast<uint32_t>(block_[4 * i + 1]) << 16 |
             static_cast<uint32_t>(block_[4 * i + 2]) << 8 |
             static_cast<uint32_t>(block_[4 * i + 3]);
    }
    for (int i = 16; i < 64; ++i) {
      const uint32_t s0 =
          Rotr(w[i - 15], 7) ^ Rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
      const uint32_t s1 =
          Rotr(w[i - 2], 17) ^ Rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
      w[i] = w[i - 16] + s0 + w[i - 7] + s1;
    }
    uint32_t a = state_[0], b = state_[1], c = state_[2], d = state_[3];
    uint32_t e = state_[4], f = state_[5], g = state_[6], h = state_[7];
    for (int i = 0; i < 64; ++i) {
      const uint32_t s1 = Rotr(e, 6) ^ Rotr(e, 11) ^ Rotr(e, 25);
      const uint32_t choose = (e & f) ^ (~e & g);
      const uint32_t t1 = h + s1 + choose + kRound[i] + w[i];
      const uint32_t s0 = Rotr(a, 2) ^ Rotr(a, 13) ^ Rotr(a, 22);
      const uint32_t majority = (a & b) ^ (a & c) ^ (b & c);
      const uint32_t t2 = s0 + majority;
      h = g;
      g = f;
      f = e;
      e = d + t1;
      d = c;
      c = b;
      b = a;
      a = t1 + t2;
    }
    state_[0] += a;
    state_[1] += b;
    state_[2] += c;
    state_[3] += d;
    state_[4] += e;
    state_[5] += f;
    state_[6] += g;
    state_[7] += h;
  }

  std::array<uint32_t, 8> state_ = {0x6a09e667, 0xbb67ae85, 0x3c6ef372,
                                    0xa54ff53a, 0x510e527f, 0x9b05688c,
                                    0x1f83d9ab, 0x5be0cd19};
  std::array<unsigned char, 64> block_{};
  size_t fill_ = 0;
  uint64_t bytes_ = 0;
};

}  // namespace

std::string Sha256Hex(const std::string& bytes) {
  Sha256 hash;
  hash.Update(reinterpret_cast<const unsigned char*>(bytes.data()),
              bytes.size());
  return hash.HexDigest();
}

std::string FileSha256Hex(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  Sha256 hash;
  constexpr size_t kChunk = 1 << 16;
  std::string buffer(kChunk, '\0');
  while (in) {
    in.read(buffer.data(), kChunk);
    hash.Update(reinterpret_cast<const unsigned char*>(buffer.data()),
                static_cast<size_t>(in.gcount()));
  }
  if (in.bad()) throw std::runtime_error("cannot read '" + path + "'");
  return hash.HexDigest();
}

void RemoveManifest(const std::string& dir) {
  fs::remove(fs::path(dir) / kManifestFile);
}

void WriteManifest(const std::string& dir,
                   const std::vector<std::string>& files) {
  json listed = json::object();
  for (const std::string& name : files) {
    const fs::path path = fs::path(dir) / name;
    listed[name] = {{"bytes", fs::file_size(path)},
                    {"sha256", FileSha256Hex(path.string())}};
  }
  oril_episodes::WriteFileAtomically(
      (fs::path(dir) / kManifestFile).string(),
      json({{"format_version", kManifestFormatVersion}, {"files", listed}})
              .dump(2) +
          "\n");
}

void VerifyManifest(const std::string& dir,
                    const std::vector<std::string>& required,
                    const std::string& what) {
  const fs::path manifest_path = fs::path(dir) / kManifestFile;
  const std::string where = what + " '" + dir + "'";
  const std::optional<std::string> text =
      TryReadTextFile(manifest_path.string());
  if (!text) {
    throw std::runtime_error(
        where + " has no " + kManifestFile +
        ": its export did not finish, or it predates integrity checks; "
        "export it again (rerun `train` on its run folder)");
  }
  json files;
  try {
    const json manifest = json::parse(*text);
    if (manifest.at("format_version").get<int>() != kManifestFormatVersion) {
      throw std::runtime_error("unsupported format_version");
    }
    files = manifest.at("files");
    if (!files.is_object()) throw std::runtime_error("'files' is no map");
  } catch (const std::exception& error) {
    throw std::runtime_error(where + ": " + manifest_path.string() +
                             " is corrupt (" + error.what() + ")");
  }
  for (const std::string& name : required) {
    if (!files.contains(name)) {
      throw std::runtime_error(where + ": " + name + " is not in its " +
                               kManifestFile);
    }
  }
  for (const auto& [name, entry] : files.items()) {
    const fs::path path = fs::path(dir) / name;
    if (!fs::is_regular_file(path)) {
      throw std::runtime_error(where + ": " + path.string() +
                               " is missing (listed in " + kManifestFile + ")");
    }
    uint64_t bytes = 0;
    std::string digest;
    try {
      bytes = entry.at("bytes").get<uint64_t>();
      digest = entry.at("sha256").get<std::string>();
    } catch (const std::exception& error) {
      throw std::runtime_error(where + ": " + manifest_path.string() +
                               " is corrupt at '" + name + "' (" +
                               error.what() + ")");
    }
    const uint64_t actual = fs::file_size(path);
    if (actual != bytes) {
      throw std::runtime_error(where + ": " + path.string() + " has " +
                               std::to_string(actual) + " bytes, " +
                               kManifestFile + " says " +
                               std::to_string(bytes) + " (truncated?)");
    }
    if (FileSha256Hex(path.string()) != digest) {
      throw std::runtime_error(where + ": " + path.string() +
                               " does not match its SHA-256 in " +
                               kManifestFile + " (the file is corrupt)");
    }
  }
}

}  // namespace oril_learning
