# egonav_add_library(video ...) — filled in by the module's author
