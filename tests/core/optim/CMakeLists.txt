# tests of core/optim
