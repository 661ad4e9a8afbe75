# The CLI's file parsers (client/cpp/cli/seeds_csv, steps_file), without a server (label unit).
clearflow_add_test(clearflow_cli_parsers_tests SOURCES cli_parsers_test.cc
                   LIBS clearflow::cli_parsers LABEL unit)
