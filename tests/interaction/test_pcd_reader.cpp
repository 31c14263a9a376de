// PCD reading: real mOSD scenes, and clear errors for broken files.
#include <fstream>

#include <gtest/gtest.h>

#include "articulate/core/error.hpp"
#include "articulate/interaction/pcd_reader.hpp"
#include "common/test_support.hpp"

namespace {

using articulate::InputError;
using articulate::interaction::read_organized_pcd;
namespace fs = std::filesystem;

std::string error_of(const fs::path& p) {
    try {
        read_organized_pcd(p);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

std::string header(const std::string& fields, const std::string& types, int w, int h,
                   const std::string& data) {
    const int n = static_cast<int>(std::count(fields.begin(), fields.end(), ' ')) + 1;
    std::string sizes, counts;
    for (int i = 0; i < n; ++i) {
        sizes += (i ? " 4" : "4");
        counts += (i ? " 1" : "1");
    }
    return "VERSION 0.7\nFIELDS " + fields + "\nSIZE " + sizes + "\nTYPE " + types + "\nCOUNT " +
           counts + "\nWIDTH " + std::to_string(w) + "\nHEIGHT " + std::to_string(h) +
           "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(w * h) + "\nDATA " + data + "\n";
}

TEST(PcdReader, ReadsAnAsciiCloudWithLabels) {
    articulate::test::TempDir tmp;
    articulate::test::write_text(tmp / "a.pcd", header("x y z label", "F F F U", 2, 2, "ascii") +
                                                    "0 0 1 1\n0.1 0 1 20\nnan nan nan 0\n0 0.1 1.5 30\n");
    const auto c = read_organized_pcd(tmp / "a.pcd");
    EXPECT_EQ(c.width, 2);
    EXPECT_EQ(c.height, 2);
    EXPECT_EQ(c.num_valid_points(), 3);
    EXPECT_FALSE(c.is_valid_point(2));
    EXPECT_EQ(c.labels[1], 20u);
    EXPECT_FLOAT_EQ(c.points[3].z(), 1.5f);
}

TEST(PcdReader, WrongFieldsNameTheFileAndTheFields) {
    articulate::test::TempDir tmp;
    articulate::test::write_text(tmp / "f.pcd", header("a b c", "F F F", 2, 1, "ascii") + "1 2 3\n4 5 6\n");
    const std::string e = error_of(tmp / "f.pcd");
    EXPECT_NE(e.find("f.pcd"), std::string::npos) << e;
    EXPECT_NE(e.find("x y z"), std::string::npos) << e;
    EXPECT_NE(e.find("a b c"), std::string::npos) << e;
}

TEST(PcdReader, NoValidPoint) {
    articulate::test::TempDir tmp;
    articulate::test::write_text(tmp / "n.pcd", header("x y z", "F F F", 2, 1, "ascii") + "nan nan nan\nnan nan nan\n");
    const std::string e = error_of(tmp / "n.pcd");
    EXPECT_NE(e.find("no valid point"), std::string::npos) << e;
}

TEST(PcdReader, TruncatedBinary) {
    articulate::test::TempDir tmp;
    std::string body(4 * 4 * 3, '\0');  // 4 points of 3 floats: 48 bytes, of which we keep 20
    articulate::test::write_text(tmp / "t.pcd", header("x y z", "F F F", 2, 2, "binary") + body.substr(0, 20));
    const std::string e = error_of(tmp / "t.pcd");
    EXPECT_NE(e.find("truncated"), std::string::npos) << e;
    EXPECT_NE(e.find("t.pcd"), std::string::npos) << e;
}

TEST(PcdReader, MissingAndNotAPcd) {
    articulate::test::TempDir tmp;
    EXPECT_NE(error_of(tmp / "none.pcd").find("no such file"), std::string::npos);
    articulate::test::write_text(tmp / "junk.pcd", "hello\n");
    EXPECT_FALSE(error_of(tmp / "junk.pcd").empty());
}

TEST(PcdReader, RealMosdSceneAndItsTruncation) {
    ARTICULATE_REQUIRE_DATA(file, "mosd/test0.pcd");
    const auto c = read_organized_pcd(file);
    EXPECT_EQ(c.width, 640);
    EXPECT_EQ(c.height, 480);
    EXPECT_GT(c.num_valid_points(), 100000);
    EXPECT_EQ(c.labels.size(), c.points.size());
    EXPECT_EQ(c.rgb.size(), cv::Size(640, 480));
    // Labels follow the mOSD scheme: 0, 1-9, 20+.
    for (uint32_t l : c.labels) ASSERT_TRUE(l == 0 || (l >= 1 && l <= 9) || l >= 20) << l;

    // The same file cut in the middle of its compressed block.
    articulate::test::TempDir tmp;
    std::ifstream in(file, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    articulate::test::write_text(tmp / "cut.pcd", bytes.substr(0, bytes.size() / 2));
    const std::string e = error_of(tmp / "cut.pcd");
    EXPECT_NE(e.find("truncated"), std::string::npos) << e;
}

}  // namespace
