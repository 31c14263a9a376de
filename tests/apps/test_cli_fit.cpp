// `articulate fit`: real logs, synthetic 3- and 7-column logs, and bad input (exit 2, the file
// named).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/test_support.hpp"

namespace articulate::test {
namespace {

using nlohmann::json;

/// A point 0.3 m from a vertical axis through (0.5, 0, 0), turned 0..60 deg; with 7 columns the
/// handle's orientation turns with it (about the same axis).
std::string door_log(bool with_orientation) {
    std::ostringstream s;
    s.precision(12);
    for (int i = 0; i <= 40; ++i) {
        const double q = 60.0 * 3.14159265358979 / 180.0 * i / 40.0;
        s << 0.5 + 0.3 * std::cos(q) << " " << 0.3 * std::sin(q) << " " << 0.1;
        if (with_orientation) s << " 0 0 " << std::sin(q / 2) << " " << std::cos(q / 2);
        s << "\n";
    }
    return s.str();
}

TEST(CliFit, RealLogsTypedAsLabelled) {
    ARTICULATE_REQUIRE_DATA(root, "articulation-logs/labels.csv");
    std::ifstream in(root);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> args{"fit"};
    std::vector<std::string> expected;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        std::stringstream s(line);
        std::string file, type;
        std::getline(s, file, ',');
        std::getline(s, type, ',');
        args.push_back((root.parent_path() / file).string());
        expected.push_back(type);
    }
    TempDir tmp;
    args.push_back("--json");
    args.push_back((tmp / "fit.json").string());
    const CommandResult r = run_cli(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json j = json::parse(read_text(tmp / "fit.json"));
    ASSERT_EQ(j.size(), expected.size());
    for (size_t i = 0; i < expected.size(); ++i) {
        EXPECT_EQ(j[i]["type"], expected[i]) << j[i]["file"];
        for (const char* key : {"file", "type", "axis", "origin", "radius", "travel", "confidence"})
            EXPECT_TRUE(j[i].contains(key)) << key;
        EXPECT_NE(r.out.find(j[i]["file"].get<std::string>()), std::string::npos);
    }
}

TEST(CliFit, SyntheticLogsBothFormats) {
    TempDir tmp;
    write_text(tmp / "door3.log", door_log(false));
    write_text(tmp / "door7.log", door_log(true));
    const CommandResult r =
        run_cli({"fit", (tmp / "door3.log").string(), (tmp / "door7.log").string(), "--json",
                 (tmp / "out.json").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("revolute"), std::string::npos);
    const json j = json::parse(read_text(tmp / "out.json"));
    ASSERT_EQ(j.size(), 2u);
    for (const json& e : j) {
        EXPECT_EQ(e["type"], "revolute");
        EXPECT_NEAR(std::abs(e["axis"][2].get<double>()), 1.0, 1e-9);
        EXPECT_NEAR(e["origin"][0].get<double>(), 0.5, 1e-9);
        EXPECT_NEAR(e["origin"][1].get<double>(), 0.0, 1e-9);
        EXPECT_NEAR(e["radius"].get<double>(), 0.3, 1e-9);
        EXPECT_NEAR(e["travel"].get<double>(), 0.3 * 60.0 * 3.14159265358979 / 180.0, 1e-9);
        EXPECT_EQ(e["columns"],
                  e["file"].get<std::string>().find("door7") != std::string::npos ? 7 : 3);
    }
}

TEST(CliFit, NoMotionIsRigid) {
    TempDir tmp;
    std::string text;
    for (int i = 0; i < 30; ++i) text += "0.4 -0.2 1.1\n";
    write_text(tmp / "still.log", text);
    const CommandResult r = run_cli({"fit", (tmp / "still.log").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("rigid"), std::string::npos);
}

TEST(CliFit, BadInputExitsTwoNamingTheFile) {
    TempDir tmp;
    write_text(tmp / "good.log", door_log(false));
    write_text(tmp / "four.log", "0 0 0\n1 2 3 4\n");
    write_text(tmp / "word.log", "0 0 0\n1 x 3\n");
    write_text(tmp / "empty.log", "# nothing\n\n");
    write_text(tmp / "short.log", "0 0 0\n0.1 0 0\n");
    for (const std::string name :
         {"missing.log", "four.log", "word.log", "empty.log", "short.log"}) {
        const std::string path = (tmp / name).string();
        const CommandResult r = run_cli(
            {"fit", (tmp / "good.log").string(), path, "--json", (tmp / "out.json").string()});
        EXPECT_EQ(r.exit_code, 2) << name;
        EXPECT_NE(r.err.find(path), std::string::npos) << name << ": " << r.err;
        EXPECT_FALSE(std::filesystem::exists(tmp / "out.json")) << name;  // no half-written output
    }
    const CommandResult noise = run_cli({"fit", (tmp / "good.log").string(), "--noise", "-1"});
    EXPECT_EQ(noise.exit_code, 2);
    EXPECT_NE(noise.err.find("noise"), std::string::npos);
    EXPECT_EQ(run_cli({"fit"}).exit_code, 2);
}

}  // namespace
}  // namespace articulate::test
