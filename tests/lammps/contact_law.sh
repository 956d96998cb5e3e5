# The exported contact law, checked in LAMMPS itself on one pair (issue 13: "test the
# pull-off force on one pair in both codes"):
#  1. pull-off: two particles of the median radius in the deck's own `pair_coeff 1 1` line,
#     one frozen, the other drawn apart slowly; the largest tensile force must be the JKR
#     pull-off (3/2) pi w R* that jamscope's law has (w = 2 gamma: the deck writes LAMMPS's gamma as w / 2), within 1 %
#     (at 10 um/s the damping force is below 1e-3 of it);
#  2. restitution: the same line with gamma = 0 (Hertz), a head-on impact at 0.1 m/s; the
#     restitution LAMMPS realises must be jamscope's e = 0.7 within 2 % (jamscope's own test,
#     tests/sim/contact/test_collisions.cpp, holds it within 1 %), although the deck gives LAMMPS
#     e = 0.601: the Tsuji coefficient that makes its damping force jamscope's.
# Skipped (exit 77) without lmp and mpirun.
set -u
jamscope=$1; dir=$2
command -v lmp >/dev/null && command -v mpirun >/dev/null || { echo "SKIP: lmp or mpirun not installed (scripts/deps.sh installs lammps, openmpi-bin)"; exit 77; }
mpi=(mpirun -np 1); [ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)
rm -rf "$dir" && mkdir -p "$dir" || exit 1
"$jamscope" export lammps --preset smoke --out "$dir/deck" > "$dir/export.txt" 2>&1 || { cat "$dir/export.txt"; exit 1; }
coeff=$(sed -n 's/^pair_coeff *1 1 //p' "$dir/deck/in.jamscope")
[ -n "$coeff" ] || { echo "FAIL: no 'pair_coeff 1 1' line in the deck"; exit 1; }
read -r E e nu gamma <<< "$(echo "$coeff" | awk '{print $2, $3, $4, $5}')"
r=70e-6
# Two equal spheres, centres 2r - d0 apart along z; atom 1 frozen, atom 2 moved by fix move.
deck() {  # $1 pair_coeff args, $2 start gap (negative: overlap), $3 velocity of atom 2 along z, $4 steps
  cat <<LMP
units si
atom_style sphere
atom_modify map array
boundary f f f
newton off
comm_modify vel yes
region box block -1e-3 1e-3 -1e-3 1e-3 -1e-3 1e-3
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single 0 0 $(python3 -c "print(2*$r + $2)")
set atom * diameter $(python3 -c "print(2*$r)")
set atom * density 2650
group a1 id 1
group a2 id 2
pair_style granular
pair_coeff * * $1
neighbor 5e-5 bin
fix f1 a1 freeze
velocity a2 set 0 0 $3
fix nve a2 nve/sphere
timestep 1e-7
variable fz equal f_f1[3]
variable vz equal vz[2]
fix out all print 10 "\$(step) \${fz} \${vz}" file trace.txt screen no
run $4
LMP
}
# 1. Pull-off: from an overlap of 0.2 um pulled apart at 10 um/s by fix move, through
#    detachment (about 0.05 um of stretch); the force on the frozen atom 1 is the pair force.
mkdir -p "$dir/pull" && (cd "$dir/pull" && deck "$coeff" -2e-7 0 0 | sed 's/^fix nve a2 nve\/sphere/fix nve a2 move linear 0 0 1e-5/;s/^run 0/run 400000/' > in.pull && "${mpi[@]}" lmp -in in.pull -log none > out.txt 2>&1) || { tail -20 "$dir/pull/out.txt"; exit 1; }
# 2. Restitution: Hertz (gamma = 0) through the same law and damping, impact at 0.1 m/s.
hertz=$(echo "$coeff" | awk '{$1="hertz/material"; $5=""; print}')
mkdir -p "$dir/bounce" && (cd "$dir/bounce" && deck "$hertz" 1e-7 -0.1 60000 > in.bounce && "${mpi[@]}" lmp -in in.bounce -log none > out.txt 2>&1) || { tail -20 "$dir/bounce/out.txt"; exit 1; }
python3 - "$dir" "$gamma" "$r" "$e" <<'PY'
import sys, math
d, gamma, r, e_lammps = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
def trace(p):
    return [tuple(map(float, l.split())) for l in open(p) if l[0].isdigit()]
pull = trace(d + "/pull/trace.txt")
w, r_eff = 2 * gamma, r / 2
pulloff = 1.5 * math.pi * w * r_eff
tensile = max(f for _, f, _ in pull)  # atom 2 is above atom 1: adhesion pulls atom 1 up (+z)
if pull[-1][1] != 0:
    print("FAIL: the pair did not detach in the pull"); sys.exit(1)
ok = True
print(f"pull-off: LAMMPS {tensile:.6e} N, jamscope's law (3/2) pi w R* = {pulloff:.6e} N, ratio {tensile / pulloff:.5f}")
if abs(tensile / pulloff - 1) > 0.01:
    print("FAIL: pull-off force differs by more than 1 %"); ok = False
b = trace(d + "/bounce/trace.txt")
if b[-1][1] != 0 or all(f == 0 for _, f, _ in b):
    print("FAIL: the impact did not make and end a contact"); sys.exit(1)
e = b[-1][2] / 0.1  # atom 2 came down at 0.1 m/s
print(f"restitution: LAMMPS realises {e:.4f} with its e = {e_lammps:.4f}; jamscope's e = 0.7")
if abs(e / 0.7 - 1) > 0.02:
    print("FAIL: restitution differs from 0.7 by more than 2 %"); ok = False
print("PASS: LAMMPS contact law matches" if ok else "FAIL")
sys.exit(0 if ok else 1)
PY
