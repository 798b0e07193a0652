// Unit tests of the library's internals: one translation unit that includes skelfit_impl.cpp, so that the
// static functions of the geometry kit, mesh preparation, sections, slicing index and pre-alignment can be
// called directly. Built as build/skelfit_internal_tests (see the Makefile).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "../skelfit_impl.cpp"

#include "internal_meshes.inl"

#include "internal_kit.inl"
#include "internal_banded.inl"
#include "internal_curves.inl"
#include "internal_prepare.inl"
#include "internal_sections.inl"
#include "internal_torso.inl"
#include "internal_prealign.inl"
#include "internal_adversarial.inl"
