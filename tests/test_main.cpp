// doctest's main for build/skelfit_tests (the public-API, tool and data tests).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
