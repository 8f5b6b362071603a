# Paper ablation: world-model data helps the VLA policy (91.6 -> 94.6 continuous, 62.8 -> 67.2 discrete).
# train.wm_ratio is the fraction of world-model samples in each batch: 0 = VLA data only, 0.5 = the paper's 1:1 mix.
# For the discrete column (the discrete baseline of ../small/spatial_discrete.yaml) run
#   rynn sweep configs/sweeps/wm_data.yaml model.head=discrete model.alpha=0 name=wm_data_discrete
base: ../small/spatial_continuous.yaml
name: wm_data
runs:
  - name: vla_only
    overrides: {train.wm_ratio: 0.0}
  - name: vla_wm
    overrides: {train.wm_ratio: 0.5}
