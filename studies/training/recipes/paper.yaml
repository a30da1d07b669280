# The paper's text: SB3's PPO defaults and the paper's training options, nothing else.
sb3: {}
training: {}
