# tests/sim: closed-loop simulator tests (populated below).
