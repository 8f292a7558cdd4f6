#!/usr/bin/env bash
# The walled plastic pit (cases/pit_walls_plastic.toml: walls of 2500 kg/m^3 in soil of 1800,
# Mohr-Coulomb) balances in place in the corrected formulation: the relaxation ends at rest
# within its 40 / zeta, the particles where the lattice put them. In the paper's formulation
# it does not (the pair force's m_j / rho_j^2 at the walls' density jump, cases/README.md,
# "Balanced start"). A long check (`ctest -L long`): about 2 minutes on one core.
# Usage: test_pit_balance.sh IKSPH SRC
set -eu
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$1" run "$2/cases/pit_walls_plastic.toml" --out "$work/balanced" --no-figures --threads 1 \
  --set geostatic.balance=true --set physics.formulation=corrected --max-steps 1 > "$work/log"
grep "^balanced start: " "$work/log"
