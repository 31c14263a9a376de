// The library snippet of the README, compiled with the project so that it cannot drift.
//   usage: example_quickstart SEQUENCE_DIR MODEL_JSON
#include <iostream>

#include "articulate/core/error.hpp"
#include "articulate/io/frame_source.hpp"
#include "articulate/io/model_io.hpp"
#include "articulate/pipeline/katz2013.hpp"

int main(int argc, char** argv) {
    if (argc != 3) {
        std::cerr << "usage: example_quickstart SEQUENCE_DIR MODEL_JSON\n";
        return 2;
    }
    try {
        // README snippet begins
        auto source = articulate::io::open_frame_source(argv[1]);  // throws InputError
        articulate::pipeline::Katz2013Config config;                // documented defaults
        articulate::pipeline::PipelineResult result =
            articulate::pipeline::run_katz2013(*source, config);
        if (!result.articulation_observed) std::cerr << result.message << "\n";
        articulate::io::write_model_json(argv[2], result.model);
        // README snippet ends
        std::cout << result.model.bodies.size() << " bodies, " << result.model.joints.size()
                  << " joints\n";
    } catch (const articulate::InputError& e) {
        std::cerr << "example_quickstart: error: " << e.what() << "\n";
        return 2;
    }
    return 0;
}
