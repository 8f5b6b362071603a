// Reads a LeRobot v2.1 dataset written by rynn with DuckDB (parquet) and ffprobe (mp4) and prints one JSON object
// {episodes: [{rows: [...], videos: {key: {codec, frames, width, height}}}]} for the round-trip test.
// Usage: node tests/reference/data_verify_lerobot.mjs DATASET_DIR
import { DuckDBInstance } from '@duckdb/node-api';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

const dir = process.argv[2];
const info = JSON.parse(fs.readFileSync(path.join(dir, 'meta', 'info.json'), 'utf8'));
const db = await (await DuckDBInstance.create(':memory:')).connect();
const videoKeys = Object.entries(info.features).filter(([, f]) => f.dtype === 'video').map(([k]) => k);
const fill = (tpl, vals) => tpl.replace(/\{(\w+)(?::0(\d+)d)?\}/g, (_, k, w) => (w ? String(vals[k]).padStart(Number(w), '0') : String(vals[k])));
const episodes = [];
for (let e = 0; e < info.total_episodes; e++) {
  const vals = { episode_chunk: Math.floor(e / info.chunks_size), episode_index: e };
  const file = path.join(dir, fill(info.data_path, vals));
  const r = await db.runAndReadAll(`SELECT "observation.state" AS state, "action" AS action, timestamp, frame_index, episode_index, "index", task_index
                                    FROM read_parquet('${file}') ORDER BY "index"`);
  const rows = r.getRowsJson().map((x) => ({ state: x[0], action: x[1], timestamp: x[2], frame_index: Number(x[3]),
                                            episode_index: Number(x[4]), index: Number(x[5]), task_index: Number(x[6]) }));
  const videos = {};
  for (const key of videoKeys) {
    const v = path.join(dir, fill(info.video_path, { ...vals, video_key: key }));
    const p = JSON.parse(execFileSync('ffprobe', ['-v', 'error', '-count_frames', '-select_streams', 'v:0', '-show_entries',
      'stream=codec_name,nb_read_frames,width,height', '-of', 'json', v]).toString()).streams[0];
    videos[key] = { codec: p.codec_name, frames: Number(p.nb_read_frames), width: p.width, height: p.height };
  }
  episodes.push({ rows, videos });
}
console.log(JSON.stringify({ episodes }));
