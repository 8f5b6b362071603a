# long_pair_widen_ft.yaml (4500 steps from the Object pair model, bins widened to Long's data: 0 / 20, reached 14,
# lifted 2) on 80 Long DART demos instead of 40: the Object row went from 4 to 6 / 20 at 5000 steps when its
# DART demos went from 40 to 80, and the pair model saw 120 soup demos on the Object scene before Long's 40.
#   rynn train configs/small/object_pair_regions_dart80_ft.yaml   (the starting run)
#   rynn train configs/small/long_pair_d80_widen_ft.yaml
#   rynn eval runs/long_pair_d80_widen_ft --trials 20 --videos 1 --threads 1
base: long_pair_widen_ft.yaml
name: long_pair_d80_widen_ft
data:
  path: runs/_data/small_long_regions_t0_d80_dart05
  demos: 80
