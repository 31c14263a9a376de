articulate_add_stage(pipeline DEPS articulate::core articulate::io articulate::tracking
                     articulate::segmentation articulate::motion articulate::kinematics)
