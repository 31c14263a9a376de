#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "articulate/eval/suite.hpp"

namespace articulate::eval {

namespace {

std::string fixed(double x, int digits) {
    if (!std::isfinite(x)) return "-";
    std::ostringstream os;
    os.setf(std::ios::fixed);
    os.precision(digits);
    os << x;
    return os.str();
}

double median(std::vector<double> xs) {
    xs.erase(std::remove_if(xs.begin(), xs.end(), [](double x) { return !std::isfinite(x); }),
             xs.end());
    if (xs.empty()) return std::nan("");
    std::sort(xs.begin(), xs.end());
    const size_t n = xs.size();
    return n % 2 ? xs[n / 2] : 0.5 * (xs[n / 2 - 1] + xs[n / 2]);
}

double mean(const std::vector<double>& xs) {
    double s = 0;
    int n = 0;
    for (const double x : xs)
        if (std::isfinite(x)) s += x, ++n;
    return n ? s / n : std::nan("");
}

nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

bool scored(const CaseResult& c) { return c.ok && c.evaluation.has_value(); }

void case_table(std::ostringstream& os, const SuiteResult& r) {
    os << "| case | frames | features | bodies true / est / matched | joint types correct "
          "| axis angle [deg] | axis position [mm] | value RMSE rev. [deg] | value RMSE pris. [mm] "
          "| ARI | F0.5 | pipeline [ms/frame] |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const CaseResult& c : r.cases) {
        if (c.kind == "logs") continue;
        if (!scored(c)) {
            os << "| " << c.name << " | could not run: " << c.message << " | | | | | | | | | | |\n";
            continue;
        }
        const ModelEvaluation& e = *c.evaluation;
        os << "| " << c.name << " | " << c.frames << " | " << c.features << " | " << c.true_bodies
           << " / " << c.estimated_bodies << " / " << c.matched_bodies << " | "
           << e.confusion.correct() << " / " << e.confusion.total() << " | "
           << fixed(e.mean_axis_angle_deg(), 1) << " | "
           << fixed(e.mean_axis_position_m() * 1000.0, 0) << " | "
           << fixed(e.mean_value_rmse_deg(), 1) << " | " << fixed(e.mean_value_rmse_mm(), 0)
           << " | " << (e.adjusted_rand ? fixed(*e.adjusted_rand, 2) : "-") << " | "
           << fixed(e.mean_f05(), 2) << " | "
           << fixed(c.frames > 0 ? 1000.0 * c.pipeline_seconds / c.frames : std::nan(""), 1)
           << " |\n";
    }
}

// One row per (kind, noise): joint type accuracy over all true joints, medians of the rest.
void summary_table(std::ostringstream& os, const SuiteResult& r) {
    struct Group {
        TypeConfusion confusion;
        std::vector<double> angle, position, rmse_deg, rmse_mm, ari, f05;
        int cases = 0, failed = 0;
    };
    std::map<std::pair<std::string, double>, Group> groups;
    for (const CaseResult& c : r.cases) {
        if (c.kind == "logs") continue;
        Group& g = groups[{c.kind, c.kind == "sim" ? c.noise : -1.0}];
        ++g.cases;
        if (!scored(c)) {
            ++g.failed;
            continue;
        }
        const ModelEvaluation& e = *c.evaluation;
        g.confusion += e.confusion;
        g.angle.push_back(e.mean_axis_angle_deg());
        g.position.push_back(e.mean_axis_position_m() * 1000.0);
        g.rmse_deg.push_back(e.mean_value_rmse_deg());
        g.rmse_mm.push_back(e.mean_value_rmse_mm());
        g.ari.push_back(e.adjusted_rand ? *e.adjusted_rand : std::nan(""));
        g.f05.push_back(e.mean_f05());
    }
    if (groups.empty()) return;
    os << "\n| cases | noise scale | runs (failed) | joint type accuracy | median axis angle [deg] "
          "| median axis position [mm] | median value RMSE rev. [deg] / pris. [mm] | mean ARI "
          "| mean F0.5 |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& [key, g] : groups) {
        os << "| " << (key.first == "sim" ? "built-in scenes" : "PartNet-Mobility (--urdf)")
           << " | " << (key.second >= 0 ? fixed(key.second, 0) : "1") << " | " << g.cases << " ("
           << g.failed << ") | " << g.confusion.correct() << " / " << g.confusion.total() << " = "
           << fixed(g.confusion.accuracy(), 2) << " | " << fixed(median(g.angle), 1) << " | "
           << fixed(median(g.position), 0) << " | " << fixed(median(g.rmse_deg), 1) << " / "
           << fixed(median(g.rmse_mm), 0) << " | " << fixed(mean(g.ari), 2) << " | "
           << fixed(mean(g.f05), 2) << " |\n";
    }
    TypeConfusion all;
    for (const auto& [key, g] : groups) all += g.confusion;
    os << "\nJoint types over all simulated cases (rows: truth):\n\n" << all.to_markdown();
}

void runtime_table(std::ostringstream& os, const SuiteResult& r) {
    std::map<std::string, std::vector<double>> per_frame_ms;
    std::vector<std::string> order;
    std::vector<double> totals, sims;
    for (const CaseResult& c : r.cases) {
        if (!scored(c) || c.frames <= 0) continue;
        for (const pipeline::StageTiming& t : c.timings) {
            if (!per_frame_ms.count(t.stage)) order.push_back(t.stage);
            per_frame_ms[t.stage].push_back(1000.0 * t.seconds / c.frames);
        }
        totals.push_back(c.pipeline_seconds);
        sims.push_back(c.simulate_seconds);
    }
    if (totals.empty()) return;
    os << "\nRuntime of the Katz 2013 pipeline (medians over " << totals.size()
       << " sequences):\n\n| stage | per frame [ms] |\n|---|---|\n";
    for (const std::string& s : order)
        os << "| " << s << " | " << fixed(median(per_frame_ms[s]), 2) << " |\n";
    os << "| whole pipeline, per sequence [s] | " << fixed(median(totals), 2) << " |\n"
       << "| rendering the sequence (simulator), per sequence [s] | " << fixed(median(sims), 2)
       << " |\n";
}

void logs_table(std::ostringstream& os, const CaseResult& c) {
    if (!c.logs) {
        os << "\nArticulation logs could not run: " << c.message << "\n";
        return;
    }
    const LogsEvaluation& l = *c.logs;
    os << "\nReal articulation logs (joint estimator on each trajectory):\n\n"
          "| mechanism | true type | trials | type correct | axis spread [deg] "
          "| radius mean [cm] | radius std [cm] |\n|---|---|---|---|---|---|---|\n";
    for (const MechanismSummary& m : l.mechanisms) {
        os << "| " << m.mechanism << " | " << to_string(m.truth) << " | " << m.trials << " | "
           << m.correct << " | " << fixed(m.axis_spread_deg, 1) << " | "
           << fixed(m.radius_mean * 100.0, 1) << " | " << fixed(m.radius_std * 100.0, 1) << " |\n";
    }
    os << "\nType accuracy " << l.confusion.correct() << " / " << l.confusion.total() << " = "
       << fixed(l.confusion.accuracy(), 2) << "; " << l.failures << " logs failed.\n\n"
       << l.confusion.to_markdown();
}

nlohmann::json logs_json(const LogsEvaluation& l) {
    nlohmann::json j;
    j["type_accuracy"] = number(l.confusion.accuracy());
    j["failures"] = l.failures;
    j["logs"] = nlohmann::json::array();
    for (const LogResult& r : l.results) {
        j["logs"].push_back({{"file", r.log.name},
                             {"mechanism", r.log.mechanism},
                             {"true_type", std::string(to_string(r.log.truth))},
                             {"ok", r.ok},
                             {"message", r.message},
                             {"estimated_type", std::string(to_string(r.estimate))},
                             {"axis", {r.axis.x(), r.axis.y(), r.axis.z()}},
                             {"radius_m", r.radius},
                             {"confidence", r.confidence},
                             {"frames", r.frames},
                             {"seconds", r.seconds}});
    }
    j["mechanisms"] = nlohmann::json::array();
    for (const MechanismSummary& m : l.mechanisms) {
        j["mechanisms"].push_back({{"mechanism", m.mechanism},
                                   {"true_type", std::string(to_string(m.truth))},
                                   {"trials", m.trials},
                                   {"correct", m.correct},
                                   {"axis_spread_deg", number(m.axis_spread_deg)},
                                   {"radius_mean_m", number(m.radius_mean)},
                                   {"radius_std_m", number(m.radius_std)}});
    }
    return j;
}

}  // namespace

std::string to_markdown(const SuiteResult& r) {
    std::ostringstream os;
    os << "## Suite '" << r.name << "': " << r.cases.size() << " cases, " << r.failures
       << " could not run, " << fixed(r.seconds, 0) << " s\n\n";
    bool any_sequence = false;
    for (const CaseResult& c : r.cases) any_sequence |= c.kind != "logs";
    if (any_sequence) {
        case_table(os, r);
        summary_table(os, r);
        runtime_table(os, r);
    }
    for (const CaseResult& c : r.cases)
        if (c.kind == "logs") logs_table(os, c);
    return os.str();
}

nlohmann::json to_json(const SuiteResult& r) {
    nlohmann::json j;
    j["suite"] = r.name;
    j["failures"] = r.failures;
    j["seconds"] = r.seconds;
    j["cases"] = nlohmann::json::array();
    for (const CaseResult& c : r.cases) {
        nlohmann::json jc{{"name", c.name},
                          {"scene", c.scene},
                          {"kind", c.kind},
                          {"seed", c.seed},
                          {"noise_scale", c.noise},
                          {"ok", c.ok},
                          {"message", c.message},
                          {"frames", c.frames},
                          {"features", c.features},
                          {"true_bodies", c.true_bodies},
                          {"estimated_bodies", c.estimated_bodies},
                          {"matched_bodies", c.matched_bodies},
                          {"simulate_seconds", c.simulate_seconds},
                          {"pipeline_seconds", c.pipeline_seconds}};
        nlohmann::json timings = nlohmann::json::object();
        for (const pipeline::StageTiming& t : c.timings) timings[t.stage] = t.seconds;
        jc["timings_seconds"] = timings;
        if (c.evaluation) jc["evaluation"] = to_json(*c.evaluation);
        if (c.logs) jc["logs"] = logs_json(*c.logs);
        j["cases"].push_back(jc);
    }
    return j;
}

}  // namespace articulate::eval
