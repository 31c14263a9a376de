articulate_add_test(test_sim SOURCES test_sensor_model.cpp test_renderer.cpp test_urdf.cpp
                    test_scene.cpp test_tabletop.cpp test_simulate.cpp
                    DEPS articulate::sim articulate::io)
