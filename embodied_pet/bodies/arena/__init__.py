"""The room the MuJoCo bodies live in, and what they share in it: the rooms (size, docks, the
ball, obstacles, skirting), the odor field their noses sample, the battery that is their hunger,
the watchdogs and the faults. Each MuJoCo body (the wheeled pet, the dog) builds on it; no body
imports another."""
