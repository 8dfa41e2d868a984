// `npm start`: serve web/dist (build it first with `npm run build`) on 127.0.0.1.
import { fileURLToPath } from "node:url";
import { startServer } from "./static-server.mjs";

const port = Number(process.argv[2] ?? 8000);
const { url } = await startServer(fileURLToPath(new URL("../dist", import.meta.url)), port);
console.log(`reachplan explorer at ${url} (Ctrl+C stops)`);
