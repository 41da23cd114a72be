// SHA-256 of scenario files (scenario::sha256_hex, GNU Nettle since issue 18 §5; OpenSSL before):
// the summaries' "sha256" must not change.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "../common/cli_runner.hpp"
#include "kosmodyn/scenario/registry.hpp"

namespace fs = std::filesystem;
using kosmodyn::scenario::sha256_hex;

// The FIPS 180-2 / NIST CSRC "SHA-256 example" messages and digests (FIPS 180-2 Appendix B.1-B.3;
// the 896-bit message from NIST's SHA-2 examples), independent of any implementation.
TEST(Sha256, NistVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu"),
            "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// Every shipped scenario file hashes as coreutils' sha256sum (an implementation independent of
// both Nettle and OpenSSL) says: what summary.json's scenario.sha256 held before the change.
TEST(Sha256, EveryShippedScenarioAsSha256sum) {
  std::map<std::string, std::string> ours;
  std::string files;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(KOSMODYN_SOURCE_DIR) / "scenarios")) {
    if (!e.is_regular_file() || e.path().extension() != ".yaml") continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    ours[e.path().string()] = sha256_hex(ss.str());
    files += " '" + e.path().string() + "'";
  }
  ASSERT_GE(ours.size(), 40u);
  const std::string out = kosmodyn::testing::command_output("sha256sum" + files);
  std::istringstream lines(out);
  std::size_t checked = 0;
  for (std::string digest, name; lines >> digest >> name; ++checked) {
    ASSERT_TRUE(ours.count(name)) << name;
    EXPECT_EQ(ours[name], digest) << name;
  }
  EXPECT_EQ(checked, ours.size()) << "sha256sum output:\n" << out;
}
