# tests of core/cpg
