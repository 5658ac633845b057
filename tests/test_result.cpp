// Result's accessor contract (gregfold/result.h): value() on an error and
// error() on a value stop the program with a message, never throw; the
// checked accessors answer for either state.
#include <string>
#include <type_traits>

#include <gtest/gtest.h>

#include <gregfold/result.h>

namespace gregfold {
namespace {

Result<int> failed() { return Error{ErrorCode::parse, "line 3: expected a number"}; }

TEST(ResultDeathTest, ValueOnAnErrorStopsWithTheErrorsMessage) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    const std::string expected = std::string("Result::value\\(\\) called on an error \\(") + to_string(ErrorCode::parse) +
                                 "\\): line 3: expected a number";
    EXPECT_DEATH((void)failed().value(), expected);
}

TEST(ResultDeathTest, ValueOfAConstErrorStopsToo) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    const Result<std::string> r = Error{ErrorCode::io, "cannot open a.json"};
    const std::string expected = std::string("called on an error \\(") + to_string(ErrorCode::io) + "\\): cannot open a.json";
    EXPECT_DEATH((void)r.value(), expected);
}

TEST(ResultDeathTest, ErrorOnAValueStops) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    const Result<int> r = 7;
    EXPECT_DEATH((void)r.error(), "Result::error\\(\\) called on a Result that holds a value");
}

TEST(ResultDeathTest, ErrorOnASuccessfulStatusStops) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    const Status s;
    EXPECT_DEATH((void)s.error(), "Result::error\\(\\) called on a Result that holds a value");
}

TEST(Result, AccessorsAreNoexcept) {
    Result<int> r = 1;
    static_assert(noexcept(r.value()) && noexcept(r.error()) && noexcept(r.value_if()));
    static_assert(noexcept(Status{}.error()));
    SUCCEED();
}

TEST(Result, ValueIfIsNullOnAnError) {
    Result<int> bad = failed();
    EXPECT_EQ(bad.value_if(), nullptr);
    Result<int> good = 42;
    ASSERT_NE(good.value_if(), nullptr);
    EXPECT_EQ(*good.value_if(), 42);
}

TEST(Result, ValueOrGivesTheFallbackOnlyOnAnError) {
    EXPECT_EQ(failed().value_or(-1), -1);
    EXPECT_EQ(Result<int>(5).value_or(-1), 5);
    const Result<std::string> named = std::string("sleeve");
    EXPECT_EQ(named.value_or("none"), "sleeve");
}

TEST(Result, ValueMovesOutOfARvalue) {
    Result<std::string> r = std::string(100, 'x');
    const std::string taken = std::move(r).value();
    EXPECT_EQ(taken.size(), 100u);
}

} // namespace
} // namespace gregfold
