# One DAgger iteration on Table (1)'s Object row (object_pair_regions_dart80_ft: 26 / 50; offline it predicts
# well, in closed loop it closes 4-6 cm off the can, in states its demos never show). `rynn dagger` lets that
# policy drive from 40 fresh layouts a task (seed 1) while the expert labels every step, half of the steps
# running the expert's action (beta 0.5); the successful episodes join the run's 40 + 40 DART demos. The
# fine-tune is the control object_pair_regions_dart80_ft_more.yaml (3000 steps, a new cosine cycle from the same
# weights: 11 / 50 on the same demos alone) with the aggregate as its data.
#   rynn train configs/small/object_pair_regions_dart80_ft.yaml   (the driving run)
#   rynn dagger runs/object_pair_regions_dart80_ft --out runs/_data/small_object_pair_dart_dagger1 --episodes 40 --base runs/_data/small_object_pair_regions_d40_dart05
#   rynn train configs/small/object_pair_dart_dagger1_ft.yaml
#   rynn eval runs/object_pair_dart_dagger1_ft --suite object --tasks 0 --trials 50 --videos 1 --threads 1 --policy-only --open-loop 0 --out runs/object_pair_dart_dagger1_ft/object_t0_50
base: object_pair_regions_dart80_ft_more.yaml
name: object_pair_dart_dagger1_ft
data:
  path: runs/_data/small_object_pair_dart_dagger1
