"""``python -m webline.kinds``: the kernel's roller columns, codes and kinds, as derived
from the declarations (what kernel/layout.py holds at import)."""

from __future__ import annotations

from . import CONTROLLERS, KINDS, PARTS, SLIP_MODELS, Kind, codes, columns, layout_hash


def main() -> None:
    numbers = columns()
    owners = [*PARTS, *KINDS, *CONTROLLERS.values(), *SLIP_MODELS.values()]
    print(f"layout hash {layout_hash()}")
    for array in ("RI", "RP", "RO"):
        print(f"\n{array}: {numbers[f'N_{array}']} columns")
        seen = set()
        for owner in owners:
            own = owner.ri + owner.rp + owner.ro if isinstance(owner, Kind) else owner.slots
            for slot in own:
                if slot.array == array and slot.name not in seen:
                    seen.add(slot.name)
                    print(f"  {numbers[slot.name]:3d}  {slot.name:24s} {owner.name:18s} {slot.doc}")
    print("\ncodes:", ", ".join(f"{k}={v}" for k, v in codes().items()))
    print("kinds:", ", ".join(f"{k.name} ({k.kernel or 'no roller'})" for k in KINDS))


if __name__ == "__main__":
    main()
