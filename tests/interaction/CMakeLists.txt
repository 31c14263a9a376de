articulate_add_test(test_interaction SOURCES test_push_proposals.cpp test_pcd_reader.cpp
                    test_grasp_pose.cpp test_push_loop.cpp DEPS articulate::interaction)
# The loop against the simulator (a later stage), when it is built.
if(TARGET articulate_sim)
  articulate_add_test(test_push_loop_sim SOURCES test_push_loop_sim.cpp
                      DEPS articulate::interaction articulate::sim)
endif()
