#!/bin/bash
# The GMR rows of docs/results.md's departures table (notes (a) and (b)): the number of components K and the
# EM initialisation of PICK, PLACE and POUR, measured on the dev split. Copies of the shipped skill folders
# with another `encoders: gmr:` setting, and copies as shipped, are trained, reproduced and run through the
# generalisation campaign. Everything is written below OUT; the shipped folders are only read.
#
#   bash docs/eval/gmr_departures.sh OUT        (from the repository's root; about 5 min on 2 cores)
set -euo pipefail
OUT=${1:?usage: bash docs/eval/gmr_departures.sh OUT}
mkdir -p "$OUT/skills"
variant() {  # variant SKILL NAME SETTING: a copy of skills/SKILL with encoders: {gmr: SETTING}
  mkdir -p "$OUT/skills/$2"
  cp -r "skills/$1/demos" "$OUT/skills/$2/"
  sed '/^encoders:/,$d' "skills/$1/skill.yaml" > "$OUT/skills/$2/skill.yaml"
  printf 'encoders:\n  gmr: %s\n' "$3" >> "$OUT/skills/$2/skill.yaml"
}
shipped() {  # shipped SKILL NAME: a copy of skills/SKILL as it is
  mkdir -p "$OUT/skills/$2"
  cp -r "skills/$1/demos" "skills/$1/skill.yaml" "$OUT/skills/$2/"
}
shipped pick pick_k6_phase
shipped place place_k3_phase
shipped pour pour_k3_phase
variant pick pick_k3_kmeans "{n_components: 3, init: kmeans}"
variant pick pick_k3_phase "{n_components: 3}"
variant place place_k3_kmeans "{n_components: 3, init: kmeans}"
variant place place_k6_phase "{n_components: 6}"
variant pour pour_k3_kmeans "{n_components: 3, init: kmeans}"
variant pour pour_k6_phase "{n_components: 6}"
measure() {  # measure NAME FOLDER TRIALS
  skilldsl train "$2" --encoder gmr -q
  skilldsl reproduce "$2" --encoder gmr --json > "$OUT/$1.reproduction.json"
  skilldsl eval "$2" --task tasks/pour_drink.task --campaign generalisation --encoders gmr --trials "$3" \
    --split dev --workers 1 --no-progress --out "$OUT/$1" > "$OUT/$1.log" 2>&1
  echo "$1: $(grep -E '^\| (PICK|PLACE|POUR) \|' "$OUT/$1/generalisation.md" | head -1)"
}
for name in pick_k6_phase pick_k3_phase pick_k3_kmeans; do measure "$name" "$OUT/skills/$name" 10; done
for name in place_k3_phase place_k3_kmeans place_k6_phase pour_k3_phase pour_k3_kmeans pour_k6_phase; do
  measure "$name" "$OUT/skills/$name" 6
done
