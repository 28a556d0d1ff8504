target_sources(edubpt_lib PRIVATE lesson.cpp mis_weight.cpp strategy_film.cpp bitmap_font.cpp inspect.cpp inspect_drawing.cpp)
edubpt_chapter_program(bdpt demo.cpp)
