# 2500 more steps (a new cosine cycle) from long_pair_ft.yaml's weights (4500 steps from the Object pair model on
# Long's 40 DART demos: 0 / 20, reached 17, lifted 4, one soup and one sauce placed): the Object row rose with passes
# (0 / 20 at 2500 steps, 4 at 5000, 10 at 9000 with the pair data), so Long at 7000 steps from the pair model.
#   rynn train configs/small/long_pair_ft.yaml        (the starting run)
#   rynn train configs/small/long_pair_ft_more.yaml
#   rynn eval runs/long_pair_ft_more --trials 20 --videos 1 --threads 1
base: long_pair_ft.yaml
name: long_pair_ft_more
train:
  steps: 2500
  init_from: runs/long_pair_ft
