articulate_add_test(test_kinematics SOURCES test_geometry.cpp test_joint_fit.cpp
                    test_kinematic_structure.cpp test_real_logs.cpp test_joint_support.cpp
                    DEPS articulate::kinematics articulate::io)
