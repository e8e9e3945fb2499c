# sources of core/optim
