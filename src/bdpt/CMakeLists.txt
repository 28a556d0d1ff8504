target_sources(edubpt_lib PRIVATE bdpt.cpp lesson.cpp renderer.cpp strategy_images.cpp)
