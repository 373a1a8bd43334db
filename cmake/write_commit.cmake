# Run at every build (not only at configure time), so the commit that
# `--version` and each catalog's code_version name is the one just built.
# The header is rewritten only when the commit changes, so an unchanged tree
# does not relink.
execute_process(COMMAND git -C ${SOURCE_DIR} describe --always --dirty=+dirty --abbrev=10
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT commit)
  set(commit "unknown commit")
endif()
set(text "#define JAMFARM_COMMIT \"${commit}\"\n")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUTPUT} "${text}")
endif()
