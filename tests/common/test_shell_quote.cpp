#include <array>
#include <catch2/catch.hpp>
#include <cstdio>
#include <memory>
#include <string>

#include "common/shell_quote.h"

using tether::common::shellQuote;

namespace {

// What /bin/sh makes of `printf %s WORD`: the word after quote removal.
std::string throughShell(const std::string& word) {
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(("printf %s " + word).c_str(), "r"), pclose);
  REQUIRE(p);
  std::string out;
  std::array<char, 256> buf{};
  size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p.get())) > 0) out.append(buf.data(), n);
  return out;
}

}  // namespace

TEST_CASE("shellQuote makes any text one shell word, unchanged", "[common][shell]") {
  CHECK(shellQuote("plain") == "'plain'");
  CHECK(shellQuote("it's") == "'it'\\''s'");
  for (const std::string s : {"plain", "two words", "it's", "''", "$HOME `ls` \\ \"x\" ; | & > *",
                              "runs/a b/session.lcmlog", "-n"}) {
    CAPTURE(s);
    CHECK(throughShell(shellQuote(s)) == s);
  }
}
