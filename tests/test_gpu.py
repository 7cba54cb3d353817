"""SegNet on a CUDA device (docs/gpu.md): deterministic training and predictions that agree with
the CPU's. Marked `gpu`; skipped where torch sees no CUDA device (`pytest -m gpu` on a GPU
machine runs them). The loss formulation the GPU uses is checked on every machine."""

from dataclasses import replace

import numpy as np
import pytest
import torch

from labelprop.nets.predict import predict_labels
from labelprop.nets.training import _one_hot_weighted_loss, train_segnet, weighted_loss
from test_nets import TINY, tiny, tiny_images  # noqa: F401  (fixture)

needs_cuda = pytest.mark.skipif(not torch.cuda.is_available(), reason="no CUDA device")


def on_cuda(run):
    """The same training run on the first CUDA device."""
    return replace(run, compute=replace(run.compute, device="cuda"))


def test_the_gpu_loss_equals_weighted_cross_entropy():
    """The GPU's atomics-free loss is the CPU's weighted cross-entropy, ignored class 0 included."""
    generator = torch.Generator().manual_seed(0)
    logits = torch.randn(3, 5, 7, 9, generator=generator, requires_grad=True)
    target = torch.randint(0, 5, (3, 7, 9), generator=generator)
    weights = torch.tensor([0.0, 0.5, 1.0, 2.0, 3.0])
    ours = _one_hot_weighted_loss(logits, target, weights)
    reference = torch.nn.functional.cross_entropy(logits, target, weight=weights, ignore_index=0)
    assert ours.item() == pytest.approx(reference.item(), rel=1e-5)
    (g_ours,) = torch.autograd.grad(ours, logits)
    (g_reference,) = torch.autograd.grad(reference, logits)
    assert torch.allclose(g_ours, g_reference, atol=1e-6)
    assert weighted_loss(logits, target, weights).item() == reference.item()  # the CPU keeps PyTorch's kernel


@pytest.mark.gpu
@needs_cuda
def test_cuda_training_twice_gives_equal_losses_and_weights(tiny_images):  # noqa: F811
    settings = on_cuda(TINY)
    weights = np.array([0.0, 1.0, 1.0])
    a = train_segnet(tiny_images, weights, settings, iterations=5, progress=False)
    b = train_segnet(tiny_images, weights, settings, iterations=5, progress=False)
    assert a.losses == b.losses
    for p, q in zip(a.model.state_dict().values(), b.model.state_dict().values()):
        assert torch.equal(p, q)


@pytest.mark.gpu
@needs_cuda
def test_cuda_predictions_agree_with_the_cpu(tiny_images):  # noqa: F811
    """The same weights predict the same labels on both devices, and CUDA training follows the
    CPU's losses within rounding."""
    weights = np.array([0.0, 1.0, 1.0])
    cpu = train_segnet(tiny_images, weights, tiny(hflip=False), iterations=10, progress=False)
    gpu = train_segnet(tiny_images, weights, on_cuda(tiny(hflip=False)), iterations=10, progress=False)
    assert np.allclose([loss for _, loss in gpu.losses], [loss for _, loss in cpu.losses], rtol=1e-3, atol=1e-4)
    frames = [tiny_images.arrays(i)[0] for i in range(len(tiny_images))]
    on_cpu = predict_labels(cpu.model.cpu(), frames, (24, 16), torch.device("cpu"), len(frames))
    on_gpu = predict_labels(cpu.model.to("cuda"), frames, (24, 16), torch.device("cuda"), len(frames))
    agree = np.mean([np.mean(a == b) for a, b in zip(on_cpu, on_gpu)])
    assert agree > 0.99
