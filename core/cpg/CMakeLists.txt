# sources of core/cpg
