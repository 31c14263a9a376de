#include "articulate/io/trajectory_log.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "articulate/core/error.hpp"

namespace articulate::io {

TrajectoryLog read_trajectory_log(const std::filesystem::path& path) {
    if (!std::filesystem::exists(path)) throw InputError(path.string(), "file not found");
    if (std::filesystem::is_directory(path)) throw InputError(path.string(), "is a folder, expected a log file");
    std::ifstream in(path);
    if (!in) throw InputError(path.string(), "cannot be opened");
    TrajectoryLog log;
    log.columns = 0;
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#') continue;
        std::istringstream s(line);
        std::vector<double> v;
        std::string tok;
        const std::string where = path.string() + ":" + std::to_string(line_no);
        while (s >> tok) {
            try {
                size_t used = 0;
                const double x = std::stod(tok, &used);
                if (used != tok.size() || !std::isfinite(x)) throw std::invalid_argument(tok);
                v.push_back(x);
            } catch (const std::exception&) {
                throw InputError(where, "\"" + tok + "\" is not a finite number");
            }
        }
        if (v.size() != 3 && v.size() != 7)
            throw InputError(where, "expected 3 columns (x y z) or 7 (x y z qx qy qz qw), got " +
                                        std::to_string(v.size()));
        if (log.columns == 0) log.columns = static_cast<int>(v.size());
        if (static_cast<int>(v.size()) != log.columns)
            throw InputError(where, "has " + std::to_string(v.size()) + " columns, earlier lines " +
                                        std::to_string(log.columns));
        const Eigen::Vector3d p(v[0], v[1], v[2]);
        log.positions.push_back(p);
        if (log.columns == 7) {
            Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);  // file order: qx qy qz qw
            if (q.norm() < 1e-6) throw InputError(where, "quaternion is zero");
            Pose T = Pose::Identity();
            T.linear() = q.normalized().toRotationMatrix();
            T.translation() = p;
            log.poses.push_back(T);
        }
    }
    if (log.positions.empty()) throw InputError(path.string(), "holds no poses (empty file)");
    return log;
}

}  // namespace articulate::io
