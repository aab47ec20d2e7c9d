"""The body-agnostic cognitive core: needs, arbiter, processes, steps, primitives, outcomes, trace.

Imports only the standard library and numpy; no engine, renderer or recorder.
"""
