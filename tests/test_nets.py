"""SegNet, median-frequency weights, training loop and checkpoint resume (tiny CPU cases)."""

from dataclasses import replace

import numpy as np
import pytest
import torch

from labelprop.config.segnet import ComputeConfig, NetworkConfig, TrainingConfig
from labelprop.io.images import write_color, write_label
from labelprop.nets.class_weights import class_pixel_counts, median_frequency_weights
from labelprop.nets.data import MEAN, STD, LabelledImages, Sample
from labelprop.nets.predict import predict_labels
from labelprop.nets.segnet import DecoderStage, EncoderStage, SegNet, max_unpool2x2
from labelprop.nets.training import TrainRun, load_model, save_model, train_segnet, weighted_loss

TINY = TrainRun(
    NetworkConfig(widths=[4, 8], convs=[1, 1]),
    TrainingConfig(
        batch_size=2, optimizer="adam", lr=0.01, lr_schedule="constant", weight_decay=0.0, checkpoint_every=3
    ),
    ComputeConfig(device="cpu", num_threads=1),
    seed=0,
)


def tiny(**training) -> TrainRun:
    """TINY with some of its training settings changed."""
    return replace(TINY, training=replace(TINY.training, **training))


def test_pooling_indices_unpool_back_to_the_encoder_size():
    for layout in (torch.contiguous_format, torch.channels_last):
        x = torch.randn(2, 3, 13, 18).to(memory_format=layout)  # odd height: unpooling must restore it exactly
        enc, dec = EncoderStage(3, 5, 1), DecoderStage(5, 3, 2)
        pooled, indices, prepool = enc(x)
        assert pooled.shape == (2, 5, 6, 9) and indices.shape == pooled.shape and prepool.shape == (2, 5, 13, 18)
        assert dec(pooled, indices, prepool).shape == (2, 3, 13, 18)
        # unpooling puts every pooled maximum back where the encoder found it, as MaxUnpool2d does
        unpooled = max_unpool2x2(pooled, indices, prepool)
        assert torch.equal(unpooled, torch.nn.MaxUnpool2d(2, 2)(pooled, indices, output_size=prepool.shape[-2:]))
        assert unpooled.is_contiguous(memory_format=layout)
        nonzero = unpooled != 0
        assert torch.equal(unpooled[nonzero], prepool[nonzero])
        assert int(nonzero.sum()) <= pooled.numel()


def test_unpooling_gradient_is_the_gather_at_the_indices():
    pooled, indices = torch.nn.functional.max_pool2d(torch.randn(2, 4, 10, 12), 2, 2, return_indices=True)
    pooled.requires_grad_()
    grad = torch.randn(2, 4, 10, 12)
    max_unpool2x2(pooled, indices, torch.empty(2, 4, 10, 12)).backward(grad)
    assert torch.equal(pooled.grad, grad.flatten(2).gather(2, indices.flatten(2)).view_as(pooled))


def test_segnet_output_has_input_size_and_class_channels():
    net = SegNet(11, (4, 8, 8), (1, 2, 1))
    assert net(torch.randn(1, 3, 30, 44)).shape == (1, 11, 30, 44)
    vgg = SegNet(11)
    assert len(vgg.encoder) == 5 and [len(s.convs) for s in vgg.encoder] == [2, 2, 3, 3, 3]
    with pytest.raises(ValueError):
        SegNet(11, (4, 8), (1,))


def test_median_frequency_weights_by_hand():
    # image a: 6 px class 1, 2 px class 2, 4 px unknown; image b: 3 px class 2, 1 px class 3
    a = np.array([[1, 1, 1, 1], [1, 1, 2, 2], [0, 0, 0, 0]], dtype=np.uint8)
    b = np.array([[2, 2, 2, 3]], dtype=np.uint8)
    pixels, image_pixels = class_pixel_counts([a, b], n_classes=5)
    assert pixels.tolist() == [0, 6, 5, 1, 0]
    assert image_pixels.tolist() == [0, 8, 12, 4, 0]  # labelled pixels of images containing c
    weights = median_frequency_weights(pixels, image_pixels)
    freq = {1: 6 / 8, 2: 5 / 12, 3: 1 / 4}
    median = sorted(freq.values())[1]
    assert weights[0] == 0 and weights[4] == 0
    for c, f in freq.items():
        assert weights[c] == pytest.approx(median / f)
    with pytest.raises(ValueError, match="no labelled pixels"):
        median_frequency_weights(*class_pixel_counts([np.zeros((2, 2), np.uint8)], 3))
    with pytest.raises(ValueError, match="outside"):
        class_pixel_counts([np.full((2, 2), 7, np.uint8)], 3)


def test_loss_ignores_class_0():
    logits = torch.randn(1, 3, 2, 2)
    target = torch.tensor([[[0, 1], [2, 0]]])
    w = torch.tensor([0.0, 1.0, 1.0])
    expected = torch.nn.functional.cross_entropy(logits[0].permute(1, 2, 0)[target[0] > 0], target[0][target[0] > 0])
    assert weighted_loss(logits, target, w).item() == pytest.approx(expected.item(), rel=1e-5)
    assert weighted_loss(logits, torch.zeros_like(target), w).item() == 0.0


@pytest.fixture
def tiny_images(tmp_path):
    """Four 24x16 frames: the left half is class 1 (dark), the right half class 2 (bright)."""
    rng = np.random.default_rng(0)
    samples = []
    for i in range(4):
        label = np.ones((16, 24), np.uint8)
        label[:, 12 + i % 3 :] = 2
        label[0] = 0
        rgb = np.where(label[..., None] == 2, 200, 40).astype(np.uint8) + rng.integers(
            0, 20, (16, 24, 3), dtype=np.uint8
        )
        write_color(tmp_path / f"{i}.png", rgb)
        write_label(tmp_path / f"{i}_l.png", label)
        samples.append(Sample(str(tmp_path / f"{i}.png"), str(tmp_path / f"{i}_l.png"), "s", str(i), "gt"))
    return LabelledImages(samples, size=(24, 16), n_classes=3)


def test_training_reduces_the_loss_and_predicts_the_pattern(tiny_images):
    pixels, totals = class_pixel_counts(tiny_images.labels(), 3)
    weights = median_frequency_weights(pixels, totals)
    result = train_segnet(tiny_images, weights, tiny(hflip=False, batch_size=4), iterations=25, progress=False)
    losses = [loss for _, loss in result.losses]
    assert len(losses) == 25 and np.isfinite(losses).all()
    assert np.mean(losses[-3:]) < 0.7 * losses[0]
    rgb, label = tiny_images.arrays(0)
    predicted = predict_labels(result.model, [rgb], (24, 16))[0]
    assert predicted.shape == label.shape and set(np.unique(predicted)) <= {1, 2}
    assert (predicted[label > 0] == label[label > 0]).mean() > 0.8


def test_training_is_deterministic_and_restores_torch_settings(tiny_images):
    weights = np.array([0.0, 1.0, 1.0])
    fill = torch.utils.deterministic.fill_uninitialized_memory
    a = train_segnet(tiny_images, weights, TINY, iterations=3, progress=False)
    b = train_segnet(tiny_images, weights, TINY, iterations=3, progress=False)
    assert torch.utils.deterministic.fill_uninitialized_memory == fill
    assert not torch.are_deterministic_algorithms_enabled()
    assert a.losses == b.losses
    for p, q in zip(a.model.state_dict().values(), b.model.state_dict().values()):
        assert torch.equal(p, q)


def test_resume_after_interruption_gives_the_same_weights(tiny_images, tmp_path):
    weights = np.array([0.0, 1.0, 1.5])
    decaying = tiny(lr_schedule="poly")  # the step size depends on the iteration: resuming must keep it
    straight = train_segnet(tiny_images, weights, decaying, iterations=6, progress=False)
    ckpt = tmp_path / "ckpt"
    first = train_segnet(
        tiny_images, weights, decaying, iterations=6, checkpoint_dir=ckpt, progress=False, stop_after=3
    )
    assert len(first.losses) == 3 and (ckpt / "checkpoint.pt").is_file()
    resumed = train_segnet(tiny_images, weights, decaying, iterations=6, checkpoint_dir=ckpt, progress=False)
    assert resumed.resumed_from == 3
    assert resumed.losses == straight.losses
    for p, q in zip(straight.model.state_dict().values(), resumed.model.state_dict().values()):
        assert torch.equal(p, q)
    # a checkpoint written for other settings is not resumed
    other = train_segnet(
        tiny_images, weights, tiny(lr=0.02), iterations=6, checkpoint_dir=ckpt, progress=False, stop_after=1
    )
    assert other.resumed_from == 0


def test_saved_model_round_trip(tiny_images, tmp_path):
    result = train_segnet(tiny_images, np.array([0.0, 1.0, 1.0]), TINY, iterations=1, progress=False)
    save_model(tmp_path / "m.pt", result.model, TINY.network, np.array([0.0, 1.0, 1.0]), (24, 16))
    model, meta = load_model(tmp_path / "m.pt")
    assert meta["size"] == [24, 16] and meta["widths"] == [4, 8]
    x = torch.randn(1, 3, 16, 24)
    assert torch.equal(model(x), result.model(x))
    # the same weights saved again give the same bytes (no temporary name inside the archive)
    save_model(tmp_path / "again.pt", result.model, TINY.network, np.array([0.0, 1.0, 1.0]), (24, 16))
    assert (tmp_path / "again.pt").read_bytes() == (tmp_path / "m.pt").read_bytes()


def test_batch_is_the_normalised_mirrored_images(tiny_images):
    indices, flips = [2, 0, 2], [True, False, False]
    images, targets = tiny_images.batch(indices, flips)
    assert images.shape == (3, 3, 16, 24) and images.is_contiguous(memory_format=torch.channels_last)
    assert targets.dtype == torch.int64
    for image, target, index, flip in zip(images, targets, indices, flips):
        rgb, label = tiny_images.arrays(index)
        if flip:
            rgb, label = rgb[:, ::-1], label[:, ::-1]
        expected = (rgb.astype(np.float32) / 255.0 - MEAN) / STD
        assert torch.equal(image.permute(1, 2, 0), torch.from_numpy(expected))
        assert torch.equal(target, torch.from_numpy(label.astype(np.int64)))
    assert np.array_equal(tiny_images.arrays(2)[0], tiny_images.read(2)[0])  # the batch left the cache as read
    uncached = LabelledImages(tiny_images.samples, tiny_images.size, 3, cache=False)
    assert all(torch.equal(p, q) for p, q in zip(uncached.batch(indices, flips), (images, targets)))


def test_prediction_batches_frames_of_each_size(tiny_images):
    model = SegNet(3, (4, 8), (1, 1)).eval()
    rgb = tiny_images.arrays(1)[0]
    frames = [rgb, np.ascontiguousarray(rgb[:, ::-1]), np.pad(rgb, ((0, 8), (0, 8), (0, 0))), rgb]
    together = predict_labels(model, frames, (24, 16), batch_size=3)
    alone = [predict_labels(model, [f], (24, 16))[0] for f in frames]
    assert [p.shape for p in together] == [(16, 24), (16, 24), (24, 32), (16, 24)]
    assert all(np.array_equal(p, q) for p, q in zip(together, alone))
    assert np.array_equal(together[0], together[3]) and all(set(np.unique(p)) <= {1, 2} for p in together)


def test_bad_label_file_names_the_file(tmp_path):
    write_color(tmp_path / "c.png", np.zeros((8, 8, 3), np.uint8))
    write_label(tmp_path / "l.png", np.full((8, 8), 9, np.uint8))
    data = LabelledImages([Sample(str(tmp_path / "c.png"), str(tmp_path / "l.png"), "s", "0", "gt")], (8, 8), 3)
    with pytest.raises(ValueError, match="l.png"):
        data.arrays(0)


def test_learning_rate_schedules_known_values():
    from labelprop.nets.training import learning_rate

    def schedule(name):
        return TrainingConfig(lr=0.01, lr_power=0.9, lr_schedule=name)

    assert learning_rate(schedule("constant"), 70, 100) == 0.01
    assert learning_rate(schedule("poly"), 0, 100) == pytest.approx(0.01)
    assert learning_rate(schedule("poly"), 50, 100) == pytest.approx(0.01 * 0.5**0.9)
    assert learning_rate(schedule("cosine"), 50, 100) == pytest.approx(0.005)
    assert learning_rate(schedule("cosine"), 100, 100) == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError, match="lr_schedule"):
        learning_rate(schedule("step"), 1, 100)
