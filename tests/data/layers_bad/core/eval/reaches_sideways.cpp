// A room reaching sideways (eval and train share a rank): refused too.
#include "train/trainer.h"
