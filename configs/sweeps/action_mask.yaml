# Paper ablation (Fig. 5b): the action attention mask keeps long chunks of discrete actions usable
# (54.0 -> 76.6): with the plain causal mask each action block attends to the earlier, possibly wrong, blocks.
# The mask acts on the discrete action tokens, so every run is the discrete baseline (as
# ../small/spatial_discrete.yaml: acting with the action tokens, alpha = 0 so only the cross-entropies train).
base: ../small/spatial_continuous.yaml
name: action_mask
overrides:
  model.head: discrete
  model.alpha: 0.0
grid:
  sequence.chunk: [5, 10, 20]
  sequence.action_mask: [true, false]
