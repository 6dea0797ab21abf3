// The HTTP layer's request parser, byte by byte: framing, limits and the errors it answers with.
#include "http/request_parser.hpp"

#include <gtest/gtest.h>

#include <string>

namespace waverley::server::http {
namespace {

using State = RequestParser::State;

HttpLimits small_limits() {
  HttpLimits l;
  l.max_url_bytes = 64;
  l.max_head_bytes = 512;
  l.max_header_count = 10;
  l.max_body_bytes = 100;
  return l;
}

// Feeds `bytes` one byte at a time, as the slowest client would send them.
State feed_bytewise(RequestParser& p, const std::string& bytes) {
  std::string in;
  State s = p.state();
  for (char c : bytes) {
    in += c;
    s = p.feed(in);
    if (s == State::kError) break;
  }
  return s;
}

TEST(HttpRequestParser, FixedLengthRequestByteByByte) {
  const HttpLimits limits = small_limits();
  RequestParser p(limits);
  const std::string req =
      "POST /v1/missions?x=1 HTTP/1.1\r\nHost: a\r\nContent-Length: 5\r\n"
      "Content-Type: application/json\r\n\r\nhello";
  ASSERT_EQ(feed_bytewise(p, req), State::kComplete);
  const ParsedRequest r = p.take();
  EXPECT_EQ(r.method, "POST");
  EXPECT_EQ(r.target, "/v1/missions?x=1");
  EXPECT_EQ(r.body, "hello");
  EXPECT_TRUE(r.keep_alive);
  EXPECT_EQ(r.headers.find("content-type")->second, "application/json");  // case-insensitive
  EXPECT_EQ(p.state(), State::kIdle);
}

TEST(HttpRequestParser, ChunkedBodyIsDecodedWithExtensionsAndTrailers) {
  const HttpLimits limits = small_limits();
  RequestParser p(limits);
  std::string in =
      "POST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n"
      "4;ext=1\r\nwave\r\n6\r\nrley!!\r\n0\r\nX-Trailer: t\r\n\r\nGET / HTTP/1.1\r\n\r\n";
  ASSERT_EQ(p.feed(in), State::kComplete);
  EXPECT_EQ(p.take().body, "waverley!!");
  // The pipelined next request is left for the next feed.
  ASSERT_EQ(p.feed(in), State::kComplete);
  EXPECT_EQ(p.take().method, "GET");
  EXPECT_TRUE(in.empty());
}

struct Refusal {
  const char* name;
  std::string bytes;
  ErrorCode code;
};

class HttpRequestParserRefuses : public ::testing::TestWithParam<Refusal> {};

TEST_P(HttpRequestParserRefuses, WithTheRightCode) {
  const HttpLimits limits = small_limits();
  RequestParser p(limits);
  ASSERT_EQ(feed_bytewise(p, GetParam().bytes), State::kError);
  EXPECT_EQ(p.error().code, GetParam().code) << p.error().message;
}

INSTANTIATE_TEST_SUITE_P(
    Table, HttpRequestParserRefuses,
    ::testing::Values(
        Refusal{"LongUrl", "GET /" + std::string(100, 'a') + " HTTP/1.1\r\n\r\n",
                ErrorCode::kUriTooLong},
        Refusal{"LongUrlWithoutLineEnd", "GET /" + std::string(200, 'a'), ErrorCode::kUriTooLong},
        Refusal{"TooManyHeaders",
                [] {
                  std::string s = "GET / HTTP/1.1\r\n";
                  for (int i = 0; i < 11; ++i) s += "X-" + std::to_string(i) + ": v\r\n";
                  return s + "\r\n";
                }(),
                ErrorCode::kHeadersTooLarge},
        Refusal{"HugeHeader", "GET / HTTP/1.1\r\nX: " + std::string(600, 'v'),
                ErrorCode::kHeadersTooLarge},
        Refusal{"ContentLengthOverLimit", "POST / HTTP/1.1\r\nContent-Length: 101\r\n\r\n",
                ErrorCode::kTooLarge},
        Refusal{"ChunkedOverLimit",
                "POST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n40\r\n" +
                    std::string(64, 'x') + "\r\n40\r\n",
                ErrorCode::kTooLarge},
        Refusal{"BothFramings",
                "POST / HTTP/1.1\r\nContent-Length: 3\r\nTransfer-Encoding: chunked\r\n\r\n",
                ErrorCode::kParseError},
        Refusal{"ConflictingLengths",
                "POST / HTTP/1.1\r\nContent-Length: 3\r\nContent-Length: 4\r\n\r\n",
                ErrorCode::kParseError},
        Refusal{"NegativeLength", "POST / HTTP/1.1\r\nContent-Length: -1\r\n\r\n",
                ErrorCode::kParseError},
        Refusal{"GzipCoding", "POST / HTTP/1.1\r\nTransfer-Encoding: gzip\r\n\r\n",
                ErrorCode::kUnsupported},
        Refusal{"BadChunkSize", "POST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\nzz\r\n",
                ErrorCode::kParseError},
        Refusal{"SpaceBeforeColon", "GET / HTTP/1.1\r\nHost : a\r\n\r\n", ErrorCode::kParseError},
        Refusal{"Http2Preface", "PRI * HTTP/2.0\r\n\r\n", ErrorCode::kParseError},
        Refusal{"NoVersion", "GET /\r\n\r\n", ErrorCode::kParseError}),
    [](const auto& row) { return std::string(row.param.name); });

TEST(HttpRequestParser, EndOfInputMidBodyIsAnError) {
  const HttpLimits limits = small_limits();
  RequestParser p(limits);
  std::string in = "POST / HTTP/1.1\r\nContent-Length: 10\r\n\r\nabc";
  ASSERT_EQ(p.feed(in), State::kBody);
  ASSERT_EQ(p.end_of_input(), State::kError);
  EXPECT_EQ(p.error().code, ErrorCode::kParseError);
  EXPECT_NE(p.error().message.find("after 3 bytes of 10"), std::string::npos) << p.error().message;
}

TEST(HttpRequestParser, ConnectionHeaderAndVersionDecideKeepAlive) {
  const HttpLimits limits = small_limits();
  RequestParser p(limits);
  std::string in =
      "GET / HTTP/1.1\r\nConnection: close\r\n\r\nGET / HTTP/1.0\r\n\r\n"
      "GET / HTTP/1.0\r\nConnection: Keep-Alive\r\n\r\n";
  ASSERT_EQ(p.feed(in), State::kComplete);
  EXPECT_FALSE(p.take().keep_alive);
  ASSERT_EQ(p.feed(in), State::kComplete);
  EXPECT_FALSE(p.take().keep_alive);
  ASSERT_EQ(p.feed(in), State::kComplete);
  EXPECT_TRUE(p.take().keep_alive);
}

TEST(HttpRequestParser, ExpectContinueIsReportedUntilTheBodyStarts) {
  const HttpLimits limits = small_limits();
  RequestParser p(limits);
  std::string in = "POST / HTTP/1.1\r\nContent-Length: 2\r\nExpect: 100-continue\r\n\r\n";
  ASSERT_EQ(p.feed(in), State::kBody);
  EXPECT_TRUE(p.wants_continue());
  EXPECT_EQ(p.body_bytes_expected(), 2u);
  in = "ok";
  ASSERT_EQ(p.feed(in), State::kComplete);
  EXPECT_FALSE(p.wants_continue());
}

TEST(HttpRequestParser, EmptyLinesBeforeARequestAreNotARequest) {
  const HttpLimits limits = small_limits();
  RequestParser p(limits);
  std::string in = "\r\n\r\n";
  EXPECT_EQ(p.feed(in), State::kIdle);
  in = "GET /healthz HTTP/1.1\r\n\r\n";
  EXPECT_EQ(p.feed(in), State::kComplete);
}

}  // namespace
}  // namespace waverley::server::http
