# egonav_add_library(motion ...) — filled in by the module's author
