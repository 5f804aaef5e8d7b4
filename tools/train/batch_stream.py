"""Endless shuffled batches whose position can be saved and restored.

Epoch e visits the dataset in the order permutation((seed, e)); the stream's state is just
(epoch, position in that order), so a checkpoint that stores it resumes on exactly the next
batch the uninterrupted run would have drawn (the dataset's own augmentation is seeded by
(seed, epoch, item), training_data.MixedDataset). A last partial batch is dropped.
"""
import numpy as np
import torch


class BatchStream:
    def __init__(self, ds, batch, seed, device, epoch=0, pos=0):
        if len(ds) < batch:
            raise ValueError(f"{len(ds)} training samples, fewer than one batch of {batch}")
        self.ds, self.batch, self.seed, self.device = ds, batch, seed, device
        self.epoch, self.pos = epoch, pos
        self._order = (None, None)  # (epoch, its permutation)

    def state(self):
        return {"epoch": self.epoch, "pos": self.pos}

    def __iter__(self):
        return self

    def __next__(self):
        if self.pos + self.batch > len(self.ds):
            self.epoch, self.pos = self.epoch + 1, 0
        if self._order[0] != self.epoch:
            self._order = (self.epoch,
                           np.random.default_rng((self.seed, self.epoch)).permutation(len(self.ds)))
        order = self._order[1]
        self.ds.epoch = self.epoch
        idx = order[self.pos:self.pos + self.batch]
        self.pos += self.batch
        items = [self.ds[int(i)] for i in idx]
        return {k: torch.stack([it[k] for it in items]).to(self.device) for k in items[0]}
