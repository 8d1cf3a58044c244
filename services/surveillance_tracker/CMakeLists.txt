wellclear_add_service(wellclear-tracker wellclear_tracker_app
  SOURCES tracker_config.cpp feed_plots.cpp feed_sources.cpp surveillance_tracker_app.cpp
  PUBLIC wellclear::tracking wellclear::feeds wellclear::net wellclear::geo
  PRIVATE PkgConfig::HTTPLIB)
