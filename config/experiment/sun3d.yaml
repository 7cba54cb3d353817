# @package _global_
# Paper 1's 8 annotated SUN3D sequences (Table I), as SUN3D folders place__scan (= place/scan).
# `frames` null: every frame; keyframes come from each sequence's annotation/index.json.
experiment:
  name: sun3d
  propagation_sequences:
    - {name: hotel_umd__maryland_hotel3, role: train, paper_name: hotel-umd}
    - {name: harvard_c5__hv_c5_1, role: train, paper_name: hv-c5}
    - {name: mit_76_studyroom__76-1studyroom2, role: train, paper_name: studyroom}
    - {name: mit_32_d507__d507_2, role: train, paper_name: mit-32}
    - {name: mit_dorm_next_sj__dorm_next_sj_oct_30_2012_scan1_erika, role: test, paper_name: dorm}
    - {name: harvard_c6__hv_c6_1, role: test, paper_name: hv-c6}
    - {name: harvard_c8__hv_c8_3, role: test, paper_name: hv-c8}
    - {name: mit_lab_hj__lab_hj_tea_nov_2_2012_scan1_erika, role: test, paper_name: mit-lab}
