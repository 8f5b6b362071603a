// Writes parquet fixtures with DuckDB and LeRobot v2.1 / v3.0 datasets (DuckDB parquet + ffmpeg mp4) for tests/data.
// Run from the repository root:
//   (cd tests/reference && npm install --no-save @duckdb/node-api) && node tests/reference/data_lerobot_fixtures.mjs
// Values follow closed formulas that tests/data/fixture_formulas.h recomputes in C++ (keep the two in sync).
import { DuckDBInstance } from '@duckdb/node-api';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const OUT = path.join(here, '..', 'fixtures', 'data');
const inst = await DuckDBInstance.create(':memory:');
const db = await inst.connect();

// ---- A. parquet files: every encoding/compression path, 4500 rows in 2048-row groups (3 groups) ----
const ROWS = 4500;
const table = `SELECT i::BIGINT AS idx,
  ((i * 7) % 1000 - 500)::INTEGER AS i32,
  (((i * 13) % 97)::DOUBLE / 8.0::DOUBLE)::FLOAT AS f,
  i::DOUBLE / 1000.0::DOUBLE AS d,
  'row' || (i % 17)::VARCHAR AS s,
  CASE WHEN i % 11 = 0 THEN NULL ELSE list_transform(range(i % 4), j -> (i + 0.25 * j)::FLOAT) END AS l,
  CASE WHEN i % 5 = 0 THEN NULL ELSE i::DOUBLE / 4.0::DOUBLE END AS o
  FROM range(${ROWS}) t(i)`;
const pq = path.join(OUT, 'parquet');
fs.mkdirSync(pq, { recursive: true });
const variants = {
  'v1_snappy_dict.parquet': 'COMPRESSION snappy',
  'v1_zstd_plain.parquet': 'COMPRESSION zstd, DICTIONARY_SIZE_LIMIT 1',
  'v1_uncompressed_dict.parquet': 'COMPRESSION uncompressed',
  'v2_snappy_dict.parquet': 'COMPRESSION snappy, PARQUET_VERSION v2',
  'v2_zstd_plain.parquet': 'COMPRESSION zstd, PARQUET_VERSION v2, DICTIONARY_SIZE_LIMIT 1',
};
const report = {};
for (const [name, opts] of Object.entries(variants)) {
  const f = path.join(pq, name);
  await db.run(`COPY (${table}) TO '${f}' (FORMAT parquet, ROW_GROUP_SIZE 2048, ${opts})`);
  const r = await db.runAndReadAll(`SELECT row_group_id, path_in_schema, encodings, compression FROM parquet_metadata('${f}') ORDER BY row_group_id, column_id`);
  report[name] = r.getRows().map((x) => x.map(String).join(' | '));
}
fs.writeFileSync(path.join(pq, 'encodings.txt'), Object.entries(report).map(([k, v]) => `${k}\n  ${v.join('\n  ')}`).join('\n') + '\n');

// ---- frames and numbers of the LeRobot fixtures ----
const H = 64, W = 64;
// Smooth RGB pattern (survives yuv420p): 128 + 90 sin(0.15 x + 0.1 y + 0.4 t + c + phase), truncated to uint8.
function frames(T, phase) {
  const b = Buffer.alloc(T * H * W * 3);
  let p = 0;
  for (let t = 0; t < T; t++)
    for (let y = 0; y < H; y++)
      for (let x = 0; x < W; x++)
        for (let c = 0; c < 3; c++) b[p++] = Math.trunc(128 + 90 * Math.sin(0.15 * x + 0.1 * y + 0.4 * t + c + phase));
  return b;
}
function encode(file, raw, codec, fps) {
  const tmp = path.join(os.tmpdir(), `rynn_fixture_${process.pid}.rgb`);
  fs.writeFileSync(tmp, raw);
  fs.mkdirSync(path.dirname(file), { recursive: true });
  const args = ['-v', 'error', '-y', '-f', 'rawvideo', '-pix_fmt', 'rgb24', '-s', `${W}x${H}`, '-r', String(fps), '-i', tmp];
  if (codec === 'h264') args.push('-c:v', 'libx264', '-crf', '8', '-pix_fmt', 'yuv420p');
  else args.push('-c:v', 'libsvtav1', '-crf', '20', '-preset', '8', '-g', '2', '-pix_fmt', 'yuv420p');
  execFileSync('ffmpeg', [...args, file], { stdio: ['ignore', 'ignore', 'ignore'] });
  fs.unlinkSync(tmp);
}
// state[g][k] = ((g * 5 + k * 11) % 23) * 0.5 - 3.0 for global frame g; action = state + 0.25.
const sqlState = (D) => `list_transform(range(${D}), k -> (((g * 5 + k * 11) % 23) * 0.5 - 3.0)::FLOAT)`;
const sqlAction = (D) => `list_transform(range(${D}), k -> (((g * 5 + k * 11) % 23) * 0.5 - 3.0 + 0.25)::FLOAT)`;
function episodeRows(ep, from, T, task, fps, D) {
  return `SELECT ${sqlState(D)} AS "observation.state", ${sqlAction(D)} AS "action",
    ((g - ${from})::DOUBLE / ${fps}.0::DOUBLE)::FLOAT AS timestamp, (g - ${from})::BIGINT AS frame_index,
    ${ep}::BIGINT AS episode_index, g::BIGINT AS "index", ${task}::BIGINT AS task_index
    FROM range(${from}, ${from + T}) t(g)`;
}
function features(D, cams, fps) {
  const f = {
    'observation.state': { dtype: 'float32', shape: [D], names: ['shoulder_pan', 'shoulder_lift', 'elbow_flex', 'wrist_flex', 'wrist_roll', 'gripper'] },
    action: { dtype: 'float32', shape: [D], names: ['shoulder_pan', 'shoulder_lift', 'elbow_flex', 'wrist_flex', 'wrist_roll', 'gripper'] },
    timestamp: { dtype: 'float32', shape: [1], names: null },
    frame_index: { dtype: 'int64', shape: [1], names: null },
    episode_index: { dtype: 'int64', shape: [1], names: null },
    index: { dtype: 'int64', shape: [1], names: null },
    task_index: { dtype: 'int64', shape: [1], names: null },
  };
  for (const [key, codec] of cams)
    f[key] = { dtype: 'video', shape: [H, W, 3], names: ['height', 'width', 'channels'],
               info: { 'video.fps': fps, 'video.height': H, 'video.width': W, 'video.codec': codec === 'h264' ? 'h264' : 'av1', 'video.pix_fmt': 'yuv420p' } };
  return f;
}
const D = 6, FPS = 30;
const TASKS = ['place the block inside the circle', 'place the strawberries into the cup'];

// ---- B. LeRobot v2.1: 2 episodes, one parquet + one mp4 per camera each ----
{
  const root = path.join(OUT, 'lerobot_v21');
  fs.rmSync(root, { recursive: true, force: true });
  const cams = [['observation.images.laptop', 'h264'], ['observation.images.wrist', 'av1']];
  const lens = [12, 9];
  let from = 0, epl = '', tl = '';
  for (let e = 0; e < lens.length; e++) {
    const f = path.join(root, 'data', 'chunk-000', `episode_${String(e).padStart(6, '0')}.parquet`);
    fs.mkdirSync(path.dirname(f), { recursive: true });
    await db.run(`COPY (${episodeRows(e, from, lens[e], e, FPS, D)}) TO '${f}' (FORMAT parquet, COMPRESSION snappy)`);
    cams.forEach(([key, codec], c) =>
      encode(path.join(root, 'videos', 'chunk-000', key, `episode_${String(e).padStart(6, '0')}.mp4`), frames(lens[e], e + 2 * c), codec, FPS));
    epl += JSON.stringify({ episode_index: e, tasks: [TASKS[e]], length: lens[e] }) + '\n';
    tl += JSON.stringify({ task_index: e, task: TASKS[e] }) + '\n';
    from += lens[e];
  }
  fs.mkdirSync(path.join(root, 'meta'), { recursive: true });
  fs.writeFileSync(path.join(root, 'meta', 'episodes.jsonl'), epl);
  fs.writeFileSync(path.join(root, 'meta', 'tasks.jsonl'), tl);
  fs.writeFileSync(path.join(root, 'meta', 'info.json'), JSON.stringify({
    codebase_version: 'v2.1', robot_type: 'so100', total_episodes: lens.length, total_frames: from, total_tasks: 2,
    total_videos: 4, total_chunks: 1, chunks_size: 1000, fps: FPS, splits: { train: '0:2' },
    data_path: 'data/chunk-{episode_chunk:03d}/episode_{episode_index:06d}.parquet',
    video_path: 'videos/chunk-{episode_chunk:03d}/{video_key}/episode_{episode_index:06d}.mp4',
    features: features(D, cams, FPS) }, null, 4));
}

// ---- C. LeRobot v3.0: 3 episodes in one data file and one mp4 per camera ----
{
  const root = path.join(OUT, 'lerobot_v30');
  fs.rmSync(root, { recursive: true, force: true });
  const cams = [['observation.images.front', 'av1'], ['observation.images.wrist', 'h264']];
  const lens = [5, 7, 4], tasks = [0, 1, 0];
  const total = lens.reduce((a, b) => a + b, 0);
  const data = path.join(root, 'data', 'chunk-000', 'file-000.parquet');
  fs.mkdirSync(path.dirname(data), { recursive: true });
  let from = 0;
  const parts = [], eps = [];
  for (let e = 0; e < lens.length; e++) {
    parts.push(episodeRows(e, from, lens[e], tasks[e], FPS, D));
    const vcols = cams.map(([key]) => `0::BIGINT AS "videos/${key}/chunk_index", 0::BIGINT AS "videos/${key}/file_index",
      ${from}.0::DOUBLE / ${FPS}.0::DOUBLE AS "videos/${key}/from_timestamp", ${from + lens[e]}.0::DOUBLE / ${FPS}.0::DOUBLE AS "videos/${key}/to_timestamp"`).join(', ');
    eps.push(`SELECT ${e}::BIGINT AS episode_index, ['${TASKS[tasks[e]]}'] AS tasks, ${lens[e]}::BIGINT AS length,
      0::BIGINT AS "data/chunk_index", 0::BIGINT AS "data/file_index", ${from}::BIGINT AS dataset_from_index,
      ${from + lens[e]}::BIGINT AS dataset_to_index, ${vcols}`);
    from += lens[e];
  }
  await db.run(`COPY (${parts.join(' UNION ALL ')} ORDER BY "index") TO '${data}' (FORMAT parquet, COMPRESSION zstd)`);
  const epf = path.join(root, 'meta', 'episodes', 'chunk-000', 'file-000.parquet');
  fs.mkdirSync(path.dirname(epf), { recursive: true });
  await db.run(`COPY (${eps.join(' UNION ALL ')} ORDER BY episode_index) TO '${epf}' (FORMAT parquet, COMPRESSION snappy)`);
  await db.run(`COPY (SELECT 0::BIGINT AS task_index, '${TASKS[0]}' AS task UNION ALL SELECT 1, '${TASKS[1]}' ORDER BY task_index)
    TO '${path.join(root, 'meta', 'tasks.parquet')}' (FORMAT parquet, COMPRESSION snappy)`);
  // Video files hold all episodes back to back; episode e starts at frame dataset_from_index.
  cams.forEach(([key, codec], c) => {
    const raws = lens.map((T, e) => frames(T, e + 2 * c));
    encode(path.join(root, 'videos', key, 'chunk-000', 'file-000.mp4'), Buffer.concat(raws), codec, FPS);
  });
  fs.writeFileSync(path.join(root, 'meta', 'info.json'), JSON.stringify({
    codebase_version: 'v3.0', robot_type: 'so100', total_episodes: lens.length, total_frames: total, total_tasks: 2,
    chunks_size: 1000, data_files_size_in_mb: 100, video_files_size_in_mb: 500, fps: FPS, splits: { train: '0:3' },
    data_path: 'data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet',
    video_path: 'videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4',
    features: features(D, cams, FPS) }, null, 4));
}
console.log('wrote', OUT);
