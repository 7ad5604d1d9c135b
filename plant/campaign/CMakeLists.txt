# Campaigns: parse, expand into runs, aggregate. Pure; brake-sim runs them on its threads.
add_library(brake_campaign campaign.cpp campaign_summary.cpp)
target_include_directories(brake_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brake_campaign PUBLIC brake_plant PRIVATE brake_warnings)
