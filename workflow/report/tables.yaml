# Report entry of each result table (tables/<stem>.csv): category, subcategory, what it shows,
# the rule that writes it and the config groups it depends on.
propagation_table1:
  category: "Paper 1: label propagation"
  subcategory: "Data (Table I)"
  rule: propagation_table1
  groups: experiment, split
  description: "Table I: frames and annotated keyframes per sequence (KF-all), split into propagation (KF-prop) and evaluation keyframes (KF-eval), beside paper 1's counts."
propagation_table2:
  category: "Paper 1: label propagation"
  subcategory: "Propagation accuracy (Table II)"
  rule: propagation_table2
  groups: propagation, superpixels, poses, split
  description: "Table II: global, class-average and per-class accuracy and IoU of the propagated labels per sequence and method, with 95 % intervals (a sequence: block bootstrap over its frames; the mean: t interval over the sequences): floors (copy a keyframe), raw pixel votes, the optical-flow baseline, paper 1's method as written, ours without the refinement, ours (projection_refined), and the superpixel oracle (a ceiling that reads the ground truth); on the evaluation frames and, for synthetic data, on the dense ground truth; paper 1's mean row beside its method. The notes declare the family of claims and give each claim's p before and after Holm's correction and the smallest gain the run could detect."
propagation_table2_errors:
  category: "Paper 1: label propagation"
  subcategory: "Propagation accuracy (Table II)"
  rule: propagation_table2
  groups: propagation, superpixels, poses, split
  description: "Where the remaining error of the projection methods comes from: regions no keyframe sees, superpixel boundaries (the oracle is wrong too), pose / projection error (the keyframes' own votes are wrong), and the CRF's choice, in % of the labelled pixels of the dense protocol."
propagation_coverage:
  category: "Paper 1: label propagation"
  subcategory: "Propagation accuracy (Table II)"
  rule: propagation_coverage
  groups: evidence, propagation, superpixels, poses, split
  description: "No label without evidence: per method and sequence, the share of the labelled pixels of Table II's frames that a keyframe label reaches (what a user gets labelled by default), the accuracy of those, the accuracy the filled labels have on the rest, and how many times as often a filled pixel is wrong."
propagation_table3:
  category: "Paper 1: label propagation"
  subcategory: "SegNet (Table III)"
  rule: propagation_table3
  groups: segnet, propagation
  description: "Table III: SegNet trained on ground-truth keyframes, propagated labels and their combinations, evaluated on the test sequences' keyframes (mean and standard deviation over the seeds of segnet.schedule.seeds), beside paper 1's numbers; propagation_table3_tests.csv tests each claim seed against seed, before and after Holm's correction over the family, with the smallest gain the seeds could detect."
propagation_sweep:
  category: "Paper 1: label propagation"
  subcategory: "Parameter sweeps"
  rule: propagation_sweep
  groups: experiment.sweeps.grid
  description: "Projection propagation over superpixel methods x occlusion handling x Potts weight (the propagation_sweep target)."
sweep_potts:
  category: "Paper 1: label propagation"
  subcategory: "Parameter sweeps"
  rule: sweep_table
  groups: experiment.sweeps.potts, propagation
  description: "Sequence-mean global accuracy, class-average accuracy and mean IoU against the Potts weight b, per propagation method and evaluation protocol."
sweep_split_ratio:
  category: "Paper 1: label propagation"
  subcategory: "Parameter sweeps"
  rule: sweep_table
  groups: experiment.sweeps.split_ratio, split, propagation
  description: "Sequence-mean global accuracy, class-average accuracy and mean IoU against the split ratio (fraction of annotated keyframes that propagate; each run is evaluated on its own held-out keyframes)."
poses:
  category: "Both papers: camera poses"
  subcategory: "Trajectory error"
  rule: poses_table
  groups: poses
  description: "Absolute trajectory error and relative pose error (evo) of each pose estimator against the ground-truth trajectory, per sequence."
mapping_table1:
  category: "Paper 2: semantic mapping"
  subcategory: "Segmentation (Table 1)"
  rule: mapping_table1
  groups: segmentation
  description: "Table 1: supervoxel metrics (undersegmentation error mean and median, boundary recall, segmentation accuracy, explained variation) and temporal consistency (mean segment duration, fraction of 3D points switching segment between frames, total supervoxels) of the temporally consistent segmentation, the StreamGBH baseline at matched segments per frame and at matched total supervoxels, and two controls from the same per-frame segments: without carried segments, and fresh ids every frame."
segmentation_level_curve:
  category: "Paper 2: semantic mapping"
  subcategory: "Segmentation (Table 1)"
  rule: segmentation_level_curve
  groups: segmentation
  description: "Table 1 over every StreamGBH hierarchy level (experiment.level_curve): total supervoxels against each metric, with ours and the two controls as single points; the figure is figures/segmentation/level_curve.png."
mapping_table2:
  category: "Paper 2: semantic mapping"
  subcategory: "Semantic maps (Tables 2, 3)"
  rule: mapping_table2
  groups: mapping, segmentation
  description: "Table 2: per-class accuracy of the semantic maps, beside paper 2's numbers."
mapping_table3:
  category: "Paper 2: semantic mapping"
  subcategory: "Semantic maps (Tables 2, 3)"
  rule: mapping_table3
  groups: mapping, segmentation
  description: "Table 3: accuracy of the semantic transfer variants, beside paper 2's numbers; the notes test paper 2's claim scene against scene (its family is that one test) with the smallest gain the scenes could detect beside paper 2's."
mapping_table3_ablation:
  category: "Paper 2: semantic mapping"
  subcategory: "Semantic maps (Tables 2, 3)"
  rule: mapping_table3_ablation
  groups: mapping, segmentation, experiment.mapping_ablation
  description: "Table 3 taken apart: map accuracy per scene for segments (independent, consistent, consistent without carried segments) x scores (SVM, transferred, the segment oracle as a ceiling) x fusion (vote, dense CRF over three unaries), with a floor; the claims' paired tests, before and after Holm's correction over the family, with the smallest detectable gain, are in mapping_table3_ablation_tests.csv."
robustness:
  category: "Paper 1: label propagation"
  subcategory: "Robustness curves"
  rule: robustness_table
  groups: experiment.robustness, propagation, poses, split
  description: "Accuracy (global, average per class, mean IoU, with 95 % t intervals over sequences) of ours (projection_refined), projection (without the refined terms) and optical flow against pose noise, depth-to-colour misregistration and keyframe spacing (experiment=robustness); optical flow's single run is the reference on the axes it does not depend on."
confidence_calibration:
  category: "Paper 1: label propagation"
  subcategory: "Confidence calibration"
  rule: calibration_table
  groups: propagation, superpixels, poses, split
  description: "Expected calibration error of each method's per-pixel confidence on the evaluation frames, raw and after an isotonic map fitted on the propagation keyframes only (each propagated from the others)."
annotation_budget:
  category: "Paper 1: label propagation"
  subcategory: "Annotation budget"
  rule: annotation_budget
  groups: experiment, propagation, superpixels, poses, dataset
  description: "Mean accuracy and IoU against annotated keyframes per sequence, uniform spacing against labelprop suggest, and the keyframes uniform spacing needs for the same mean IoU."
