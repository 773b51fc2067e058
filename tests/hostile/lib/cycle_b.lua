-- a module of require_cycle.lua
return require "lib.cycle_a"
