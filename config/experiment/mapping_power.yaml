# @package _global_
# Paper 2's Table 3 claim (the dense CRF over the map beats the majority vote) with enough
# scenes to decide it: 24 mapping scenes (new seeds, the recipe of the default's four). A first
# run of 16 scenes measured the gains' spread (sd about 4.3 points): its smallest detectable gain
# was 3.2, the paper's own +3.2; 24 scenes bring it to about 2.5 (80 % power at 0.05). The
# classifier is trained leaving each scene out, as in the default. Its own results folder, no
# propagation sequences; make reproduce-mapping-power (about 30 min on 2 cores), and make docs
# sets its verdict beside the default run's on the front page:
#   snakemake -j2 results_mapping_power/tables/mapping_table3.csv --config 'overrides=["experiment=mapping_power"]'
defaults:
  - paper
  - _self_

results: results_mapping_power

experiment:
  name: mapping_power
  propagation_sequences: []
  mapping_sequences:
    - {name: power1, role: train, frames: 150, keyframes: 4, seed: 201}
    - {name: power2, role: train, frames: 150, keyframes: 4, seed: 202}
    - {name: power3, role: train, frames: 150, keyframes: 4, seed: 203}
    - {name: power4, role: train, frames: 150, keyframes: 4, seed: 204}
    - {name: power5, role: train, frames: 150, keyframes: 4, seed: 205}
    - {name: power6, role: train, frames: 150, keyframes: 4, seed: 206}
    - {name: power7, role: train, frames: 150, keyframes: 4, seed: 207}
    - {name: power8, role: train, frames: 150, keyframes: 4, seed: 208}
    - {name: power9, role: train, frames: 150, keyframes: 4, seed: 209}
    - {name: power10, role: train, frames: 150, keyframes: 4, seed: 210}
    - {name: power11, role: train, frames: 150, keyframes: 4, seed: 211}
    - {name: power12, role: train, frames: 150, keyframes: 4, seed: 212}
    - {name: power13, role: train, frames: 150, keyframes: 4, seed: 213}
    - {name: power14, role: train, frames: 150, keyframes: 4, seed: 214}
    - {name: power15, role: train, frames: 150, keyframes: 4, seed: 215}
    - {name: power16, role: train, frames: 150, keyframes: 4, seed: 216}
    - {name: power17, role: train, frames: 150, keyframes: 4, seed: 217}
    - {name: power18, role: train, frames: 150, keyframes: 4, seed: 218}
    - {name: power19, role: train, frames: 150, keyframes: 4, seed: 219}
    - {name: power20, role: train, frames: 150, keyframes: 4, seed: 220}
    - {name: power21, role: train, frames: 150, keyframes: 4, seed: 221}
    - {name: power22, role: train, frames: 150, keyframes: 4, seed: 222}
    - {name: power23, role: train, frames: 150, keyframes: 4, seed: 223}
    - {name: power24, role: train, frames: 150, keyframes: 4, seed: 224}
