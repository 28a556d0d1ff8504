target_sources(edubpt_lib PRIVATE lesson.cpp mis_weight.cpp renderer.cpp strategy_images.cpp)
edubpt_chapter_program(bdpt demo.cpp)
