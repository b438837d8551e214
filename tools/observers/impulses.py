"""Helper of make_observers.sh: writes the impulse .ti3 and the flat .sp,
converts spec2cie's output to a prism CSV, and compares two tables."""
import sys

LAMS = list(range(360, 831))


def write_inputs(work):
    n = len(LAMS)
    head = ['CTI3', '', 'DESCRIPTOR "unit impulses at every nm, 360-830"', 'ORIGINATOR "prism make_observers.sh"',
            'DEVICE_CLASS "OUTPUT"', 'COLOR_REP "RGB_XYZ"', f'SPECTRAL_BANDS "{n}"', 'SPECTRAL_START_NM "360.000000"',
            'SPECTRAL_END_NM "830.000000"', 'SPECTRAL_NORM "1.000000"', '', f'NUMBER_OF_FIELDS {7 + n}',
            'BEGIN_DATA_FORMAT', 'SAMPLE_ID RGB_R RGB_G RGB_B XYZ_X XYZ_Y XYZ_Z ' + ' '.join(f'SPEC_{l}' for l in LAMS),
            'END_DATA_FORMAT', '', f'NUMBER_OF_SETS {n}', 'BEGIN_DATA']
    rows = []
    for i in range(n):
        v = ['0.0'] * n
        v[i] = '1.0'
        rows.append(f'{i + 1} 0.0 0.0 0.0 0.0 0.0 0.0 ' + ' '.join(v))
    open(f'{work}/impulses.ti3', 'w').write('\n'.join(head + rows + ['END_DATA', '']))
    sp = ['SPECT', '', 'DESCRIPTOR "equal energy"', f'SPECTRAL_BANDS "{n}"', 'SPECTRAL_START_NM "360.000000"',
          'SPECTRAL_END_NM "830.000000"', 'SPECTRAL_NORM "1.000000"', '', f'NUMBER_OF_FIELDS {n}',
          'BEGIN_DATA_FORMAT', ' '.join(f'SPEC_{l}' for l in LAMS), 'END_DATA_FORMAT', '', 'NUMBER_OF_SETS 1',
          'BEGIN_DATA', ' '.join(['1.0'] * n), 'END_DATA', '']
    open(f'{work}/E.sp', 'w').write('\n'.join(sp))


def read_ti3_xyz(path):
    lines = open(path).read().split('\n')
    fields = lines[lines.index('BEGIN_DATA_FORMAT') + 1].split()
    ix = [fields.index(f) for f in ('XYZ_X', 'XYZ_Y', 'XYZ_Z')]
    data = lines[lines.index('BEGIN_DATA') + 1:lines.index('END_DATA')]
    return [[float(r.split()[i]) for i in ix] for r in data if r.strip()]


def convert(src, dst, how):
    xyz = read_ti3_xyz(src)
    assert len(xyz) == len(LAMS)
    s = 1.0 / max(v[1] for v in xyz)
    with open(dst, 'w') as f:
        f.write(f'# {dst.split("/")[-1][:-4]}: CIE colour matching functions tabulated by {how}\n')
        f.write('# from unit impulses under an equal-energy illuminant, scaled to a peak y of 1\n')
        f.write('# (tools/observers/make_observers.sh)\n')
        f.write('wavelength_nm,x,y,z\n')
        for l, v in zip(LAMS, xyz):
            f.write(f'{l},{v[0] * s:.6g},{v[1] * s:.6g},{v[2] * s:.6g}\n')


def read_csv(path):
    rows = {}
    for line in open(path):
        if line.startswith('#') or line.startswith('wavelength') or not line.strip():
            continue
        c = line.strip().split(',')
        rows[float(c[0])] = [float(x) for x in c[1:4]]
    return rows


if __name__ == '__main__':
    if sys.argv[1] == '--compare':
        a, b = read_csv(sys.argv[2]), read_csv(sys.argv[3])
        d = max(abs(a[l][k] - b[l][k]) for l in a if l in b for k in range(3))
        print(f'argyll 1931 against prism\'s table: largest difference {d:.3g} (peak 1)')
    elif len(sys.argv) == 2:
        write_inputs(sys.argv[1])
    else:
        convert(sys.argv[2], sys.argv[3], sys.argv[4])
