# The engine (chapter "Making it fast"): the lesson's algorithms made fast, in
# files of their own. Nothing in chapters 1-7 quotes them; tests/test_engine.cpp
# holds them to the lesson.
target_sources(edubpt_lib PRIVATE scene_lanes.cpp camera_lanes.cpp four_paths.cpp bdpt_engine.cpp
                   light_tracing_engine.cpp)
# build/chapters/engine: each technique timed against the code it replaces.
edubpt_chapter_program(engine demo.cpp)
