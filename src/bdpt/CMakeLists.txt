target_sources(edubpt_lib PRIVATE bdpt.cpp strategy_images.cpp)
